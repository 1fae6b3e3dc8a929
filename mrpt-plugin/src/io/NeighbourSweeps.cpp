/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/io/NeighbourSweeps.h>
#include <placerec/verify/GeometricVerifier.h>
#include <placerec/verify/ScanRegistration.h>

#include <cmath>

namespace placerec
{
namespace
{
/** The neighbours' ICP: sweeps thinned to this voxel, every few of the
 * neighbour's points used (the sweeps overlap over tens of metres), and
 * what an alignment must reach to be used. */
constexpr double kIcpVoxelM = 0.3;
constexpr size_t kIcpQueryEvery = 4;
// Sweeps 11 m apart overlap 0.47 - 0.54 once aligned (far points are
// sparse; simulated rural drive).
constexpr double kIcpMinOverlap = 0.3;
constexpr double kIcpMaxCorrectionM = 2.0, kIcpMaxCorrectionDeg = 5.0;
}  // namespace

NeighbourSweeps::NeighbourSweeps(const LidarReadingOptions& options)
	: m_sweeps(size_t(std::max(0, options.local_map_sweeps))),
	  m_stride(size_t(std::max(1, options.local_map_stride))),
	  m_max_gap_s(options.local_map_max_gap_s),
	  m_icp(options.local_map_icp)
{
}

NeighbourSweeps::Sweep NeighbourSweeps::sweepOf(const LidarCloud& cloud)
{
	Sweep s;
	s.sequence = m_next_sequence++;
	s.timestamp_s = cloud.timestamp_s;
	s.sensor_pose_on_vehicle = cloud.sensor_pose_on_vehicle;
	s.points_sensor = std::make_shared<const Cloud>(cloud.points_sensor);
	if (m_icp)
	{
		Cloud finite;
		finite.reserve(cloud.points_sensor.size());
		for (const auto& p : cloud.points_sensor)
			if (p.allFinite()) finite.push_back(p);
		s.thinned = std::make_shared<const Cloud>(voxelThin(finite, kIcpVoxelM));
	}
	return s;
}

size_t NeighbourSweeps::sweepsWaitingAfterFront() const
{
	size_t n = 0;
	for (size_t k = 1; k < m_waiting.size(); k++)
		if (m_waiting[k].sweep) n++;
	return n;
}

void NeighbourSweeps::push(SensorFrame frame, const Trajectory& odometry, const Sink& sink)
{
	if (!enabled())
	{
		sink(frame);
		return;
	}
	Waiting w;
	if (frame.lidar) w.sweep = sweepOf(*frame.lidar);
	w.frame = std::move(frame);
	m_waiting.push_back(std::move(w));
	// The front frame is complete when it has no sweep (its sweep-less
	// place in the order only waits for the sweep before it) or the sweeps
	// after it that it needs have been read.
	while (!m_waiting.empty() && (!m_waiting.front().sweep || sweepsWaitingAfterFront() >= m_sweeps * m_stride))
		handOnFront(odometry, sink);
}

void NeighbourSweeps::flush(const Trajectory& odometry, const Sink& sink)
{
	while (!m_waiting.empty()) handOnFront(odometry, sink);
}

void NeighbourSweeps::handOnFront(const Trajectory& odometry, const Sink& sink)
{
	Waiting front = std::move(m_waiting.front());
	m_waiting.pop_front();
	if (front.sweep)
	{
		Sweep& own = *front.sweep;
		auto& out = front.frame.lidar->neighbour_points_sensor;
		auto add = [&out](const Sweep& n, const Eigen::Isometry3d& T)
		{
			const Eigen::Matrix3f R = T.linear().cast<float>();
			const Eigen::Vector3f t = T.translation().cast<float>();
			out.reserve(out.size() + n.points_sensor->size());
			for (const auto& p : *n.points_sensor) out.emplace_back(R * p + t);
		};
		// Past: m_past.back() is one sweep back; each placed this sweep
		// when it was handed on.
		for (size_t k = 1; k <= m_sweeps && k * m_stride <= m_past.size(); k++)
		{
			const Sweep& n = m_past[m_past.size() - k * m_stride];
			for (const auto& [sequence, T] : n.placed_ahead)
				if (sequence == own.sequence && T) add(n, T->inverse());
		}
		// Future: the waiting sweeps, one sweep ahead first.
		std::vector<const Sweep*> ahead_sweeps;
		size_t ahead = 0;
		for (const auto& w : m_waiting)
			if (w.sweep && ++ahead % m_stride == 0 && ahead / m_stride <= m_sweeps) ahead_sweeps.push_back(&*w.sweep);
		std::unique_ptr<PreparedScan> own_scan;
		if (m_icp && !ahead_sweeps.empty()) own_scan = std::make_unique<PreparedScan>(*own.thinned);
		for (const Sweep* n : ahead_sweeps)
		{
			const auto T = placement(own, *n, odometry, own_scan.get());
			own.placed_ahead.emplace_back(n->sequence, T);
			if (T) add(*n, *T);
		}
		own.thinned.reset();  // the sweeps after it align to their own
		m_past.push_back(own);
		while (m_past.size() > m_sweeps * m_stride) m_past.pop_front();
	}
	sink(front.frame);
}

std::optional<Eigen::Isometry3d> NeighbourSweeps::placement(
	const Sweep& own, const Sweep& neighbour, const Trajectory& odometry, const PreparedScan* own_scan) const
{
	if (std::abs(neighbour.timestamp_s - own.timestamp_s) > m_max_gap_s) return std::nullopt;
	const auto here = odometry.poseNear(own.timestamp_s, kOdometryMaxGapS);
	const auto there = odometry.poseNear(neighbour.timestamp_s, kOdometryMaxGapS);
	if (!here || !there) return std::nullopt;
	// Neighbour sensor -> its vehicle -> odometry frame -> this vehicle -> this sensor.
	const Eigen::Isometry3d by_odometry = toIsometry(
		(-(mrpt::poses::CPose3D(*here) + mrpt::poses::CPose3D(own.sensor_pose_on_vehicle)) +
		 (mrpt::poses::CPose3D(*there) + mrpt::poses::CPose3D(neighbour.sensor_pose_on_vehicle)))
			.asTPose());
	if (!own_scan) return by_odometry;
	Cloud query;
	query.reserve(neighbour.thinned->size() / kIcpQueryEvery + 1);
	for (size_t i = 0; i < neighbour.thinned->size(); i += kIcpQueryEvery) query.push_back((*neighbour.thinned)[i]);
	const ScanRegistrationResult r = own_scan->align(query, by_odometry);
	if (!r.converged || r.overlap < kIcpMinOverlap) return std::nullopt;
	const Eigen::Isometry3d correction = by_odometry.inverse() * r.T_match_query;
	if (correction.translation().norm() > kIcpMaxCorrectionM ||
		Eigen::AngleAxisd(correction.linear()).angle() > kIcpMaxCorrectionDeg * M_PI / 180)
		return std::nullopt;
	return r.T_match_query;
}

}  // namespace placerec
