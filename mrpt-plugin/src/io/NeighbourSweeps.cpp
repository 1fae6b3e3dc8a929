/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/NeighbourSweeps.h>

#include <cmath>

namespace placerec
{
namespace
{
/** How close in time an odometry pose must be to a sweep (odometry runs at
 * tens of hertz; a sweep further from it than this has no placement). */
constexpr double kOdometryMaxGapS = 1.0;
}  // namespace

NeighbourSweeps::NeighbourSweeps(const LidarReadingOptions& options)
	: m_sweeps(size_t(std::max(0, options.local_map_sweeps))),
	  m_stride(size_t(std::max(1, options.local_map_stride))),
	  m_max_gap_s(options.local_map_max_gap_s)
{
}

NeighbourSweeps::Sweep NeighbourSweeps::sweepOf(const LidarCloud& cloud)
{
	Sweep s;
	s.timestamp_s = cloud.timestamp_s;
	s.sensor_pose_on_vehicle = cloud.sensor_pose_on_vehicle;
	s.points_sensor = cloud.points_sensor;
	return s;
}

size_t NeighbourSweeps::sweepsWaitingAfterFront() const
{
	size_t n = 0;
	for (size_t k = 1; k < m_waiting.size(); k++)
		if (m_waiting[k].lidar) n++;
	return n;
}

void NeighbourSweeps::push(SensorFrame frame, const Trajectory& odometry, const Sink& sink)
{
	if (!enabled())
	{
		sink(frame);
		return;
	}
	m_waiting.push_back(std::move(frame));
	// The front frame is complete when it has no sweep (its sweep-less
	// place in the order only waits for the sweep before it) or the sweeps
	// after it that it needs have been read.
	while (!m_waiting.empty() && (!m_waiting.front().lidar || sweepsWaitingAfterFront() >= m_sweeps * m_stride))
		handOnFront(odometry, sink);
}

void NeighbourSweeps::flush(const Trajectory& odometry, const Sink& sink)
{
	while (!m_waiting.empty()) handOnFront(odometry, sink);
}

void NeighbourSweeps::handOnFront(const Trajectory& odometry, const Sink& sink)
{
	SensorFrame frame = std::move(m_waiting.front());
	m_waiting.pop_front();
	if (frame.lidar)
	{
		Sweep own = sweepOf(*frame.lidar);
		// Past: m_past.back() is one sweep back.
		for (size_t k = 1; k <= m_sweeps && k * m_stride <= m_past.size(); k++)
			addNeighbour(*frame.lidar, m_past[m_past.size() - k * m_stride], odometry);
		// Future: the waiting frames' sweeps, one sweep ahead first.
		size_t ahead = 0;
		for (const auto& f : m_waiting)
		{
			if (!f.lidar) continue;
			ahead++;
			if (ahead % m_stride == 0 && ahead / m_stride <= m_sweeps)
				addNeighbour(*frame.lidar, sweepOf(*f.lidar), odometry);
		}
		m_past.push_back(std::move(own));
		while (m_past.size() > m_sweeps * m_stride) m_past.pop_front();
	}
	sink(frame);
}

void NeighbourSweeps::addNeighbour(LidarCloud& cloud, const Sweep& neighbour, const Trajectory& odometry) const
{
	if (std::abs(neighbour.timestamp_s - cloud.timestamp_s) > m_max_gap_s) return;
	const auto here = odometry.poseNear(cloud.timestamp_s, kOdometryMaxGapS);
	const auto there = odometry.poseNear(neighbour.timestamp_s, kOdometryMaxGapS);
	if (!here || !there) return;
	// Neighbour sensor -> its vehicle -> odometry frame -> this vehicle -> this sensor.
	const mrpt::poses::CPose3D to_here =
		-(mrpt::poses::CPose3D(*here) + mrpt::poses::CPose3D(cloud.sensor_pose_on_vehicle)) +
		(mrpt::poses::CPose3D(*there) + mrpt::poses::CPose3D(neighbour.sensor_pose_on_vehicle));
	const Eigen::Matrix3f R = to_here.getRotationMatrix().asEigen().cast<float>();
	const Eigen::Vector3f t(float(to_here.x()), float(to_here.y()), float(to_here.z()));
	auto& out = cloud.neighbour_points_sensor;
	out.reserve(out.size() + neighbour.points_sensor.size());
	for (const auto& p : neighbour.points_sensor) out.emplace_back(R * p + t);
}

}  // namespace placerec
