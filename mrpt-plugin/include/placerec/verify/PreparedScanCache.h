/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/verify/ScanRefinement.h>
#include <placerec/verify/ScanRegistration.h>

#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>

namespace placerec
{
/** The prepared scans (k-d tree and surface normals: a tenth of a scan
 * refinement's cost, more for a short ICP) of the places registered
 * against most recently, so that the frames of a revisit, and both
 * streams' loops of one frame, prepare a place once. Preparing is
 * deterministic, so a cached scan registers exactly as a fresh one.
 * Thread-safe: the streams refine on their own threads, and a second
 * caller of a place being prepared waits for it. */
class PreparedScanCache
{
   public:
	/** At most `capacity` places (about 1.5 MB each at KITTI size). */
	PreparedScanCache(size_t capacity, const ScanRegistrationParams& params);

	/** Place `key`'s prepared scan, made from `scan` on its first use (the
	 * result keeps `scan` alive). */
	std::shared_ptr<const PreparedScan> get(size_t key, const std::shared_ptr<const RegistrationScan>& scan);

	size_t size() const;
	/** Places prepared so far (a cache miss each). */
	size_t prepared() const;

   private:
	struct Entry
	{
		std::shared_future<std::shared_ptr<const PreparedScan>> scan;
		uint64_t last_used = 0;
	};
	mutable std::mutex m_mutex;
	std::map<size_t, Entry> m_entries;
	uint64_t m_clock = 0;
	size_t m_prepared = 0;
	size_t m_capacity;
	ScanRegistrationParams m_params;
};

}  // namespace placerec
