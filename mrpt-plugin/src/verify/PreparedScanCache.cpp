/* Multi-sensor place recognition (placerec). */
#include <placerec/verify/PreparedScanCache.h>

#include <algorithm>

namespace placerec
{
namespace
{
/** A prepared scan with the points it refers to. */
struct HeldScan
{
	std::shared_ptr<const RegistrationScan> scan;
	PreparedScan prepared;
	HeldScan(std::shared_ptr<const RegistrationScan> s, const ScanRegistrationParams& p)
		: scan(std::move(s)), prepared(scan->points, p)
	{
	}
};
}  // namespace

PreparedScanCache::PreparedScanCache(size_t capacity, const ScanRegistrationParams& params)
	: m_capacity(std::max<size_t>(1, capacity)), m_params(params)
{
}

size_t PreparedScanCache::size() const
{
	const std::lock_guard<std::mutex> lock(m_mutex);
	return m_entries.size();
}

size_t PreparedScanCache::prepared() const
{
	const std::lock_guard<std::mutex> lock(m_mutex);
	return m_prepared;
}

std::shared_ptr<const PreparedScan> PreparedScanCache::get(
	size_t key, const std::shared_ptr<const RegistrationScan>& scan)
{
	std::promise<std::shared_ptr<const PreparedScan>> made;
	std::shared_future<std::shared_ptr<const PreparedScan>> ready;
	{
		const std::lock_guard<std::mutex> lock(m_mutex);
		const auto it = m_entries.find(key);
		if (it != m_entries.end())
		{
			it->second.last_used = ++m_clock;
			ready = it->second.scan;
		}
		else
		{
			if (m_entries.size() >= m_capacity)
				m_entries.erase(std::min_element(m_entries.begin(), m_entries.end(), [](const auto& a, const auto& b) {
					return a.second.last_used < b.second.last_used;
				}));
			m_entries[key] = {made.get_future().share(), ++m_clock};
			m_prepared++;
		}
	}
	if (ready.valid()) return ready.get();
	// Prepared outside the lock: the other stream's thread goes on.
	try
	{
		const auto held = std::make_shared<const HeldScan>(scan, m_params);
		std::shared_ptr<const PreparedScan> prepared(held, &held->prepared);
		made.set_value(prepared);
		return prepared;
	}
	catch (...)
	{
		made.set_exception(std::current_exception());
		const std::lock_guard<std::mutex> lock(m_mutex);
		m_entries.erase(key);
		throw;
	}
}

}  // namespace placerec
