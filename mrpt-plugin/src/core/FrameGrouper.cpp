/* Multi-sensor place recognition (placerec). */
#include <placerec/core/FrameGrouper.h>

#include <algorithm>
#include <cmath>

namespace placerec
{
std::vector<FrameSlots> FrameGrouper::push(SensorKind kind, double t_s, size_t id)
{
	std::vector<FrameSlots> out;
	settleBefore(t_s - 2 * m_max_dt_s, out, false);
	const auto pos = std::upper_bound(
		m_pending.begin(), m_pending.end(), t_s,
		[](double t, const Pending& p) { return t < p.t_s; });
	m_pending.insert(pos, Pending{kind, t_s, id});
	return out;
}

std::vector<FrameSlots> FrameGrouper::advanceTo(double t_s)
{
	std::vector<FrameSlots> out;
	settleBefore(t_s - 2 * m_max_dt_s, out, false);
	return out;
}

std::vector<FrameSlots> FrameGrouper::flush()
{
	std::vector<FrameSlots> out;
	settleBefore(0, out, true);
	return out;
}

void FrameGrouper::settleBefore(double t_s, std::vector<FrameSlots>& out, bool all)
{
	while (!m_pending.empty() && (all || m_pending.front().t_s < t_s))
	{
		const Pending first = m_pending.front();
		m_pending.pop_front();

		// Nearest pending observation of the other sensor within tolerance.
		auto best = m_pending.end();
		for (auto it = m_pending.begin(); it != m_pending.end(); ++it)
		{
			if (it->t_s - first.t_s > m_max_dt_s) break;
			if (it->kind == first.kind) continue;
			if (best == m_pending.end() ||
				std::abs(it->t_s - first.t_s) < std::abs(best->t_s - first.t_s))
				best = it;
		}
		// Pair only mutual nearest neighbours: if another observation of
		// `first`'s sensor is closer to that partner, the partner is its.
		if (best != m_pending.end())
		{
			const double gap = std::abs(best->t_s - first.t_s);
			for (auto it = m_pending.begin(); it != m_pending.end(); ++it)
			{
				if (it->t_s - best->t_s > gap) break;
				if (it->kind == first.kind && std::abs(it->t_s - best->t_s) < gap)
				{
					best = m_pending.end();
					break;
				}
			}
		}

		FrameSlots f;
		auto assign = [&f](const Pending& p) {
			(p.kind == SensorKind::Lidar ? f.lidar : f.camera) = p.id;
		};
		assign(first);
		double lidar_t = first.kind == SensorKind::Lidar ? first.t_s : 0;
		if (best != m_pending.end())
		{
			assign(*best);
			if (best->kind == SensorKind::Lidar) lidar_t = best->t_s;
			m_pending.erase(best);
		}
		f.timestamp_s = f.lidar ? lidar_t : first.t_s;
		out.push_back(f);
	}
}

}  // namespace placerec
