/* Multi-sensor place recognition (placerec). */
#include <placerec/io/DriveReader.h>
#include <placerec/io/FrameSelector.h>

#include <cmath>

namespace placerec
{
FrameSelector::FrameSelector(const FrameGroupingOptions& options)
	: m_min_spacing_m(options.min_spacing_m), m_min_interval_s(options.min_interval_s)
{
}

bool FrameSelector::take(const SensorFrame& frame, const Trajectory& odometry)
{
	if (!selecting()) return true;
	bool spaced = true, unknown = false;
	if (m_min_spacing_m > 0)
	{
		if (const auto pose = odometry.poseNear(frame.timestamp_s, kOdometryMaxGapS))
		{
			if (m_last_pose)
				m_driven_m += std::hypot(pose->x - m_last_pose->x, pose->y - m_last_pose->y, pose->z - m_last_pose->z);
			m_last_pose = pose;
			spaced = !m_last_taken_s || m_driven_m >= m_min_spacing_m;
		}
		else
			unknown = m_last_taken_s.has_value();
	}
	const bool waited = !m_last_taken_s || frame.timestamp_s - *m_last_taken_s >= m_min_interval_s;
	if (!spaced || !waited) return false;
	m_without_odometry += unknown ? 1 : 0;
	m_last_taken_s = frame.timestamp_s;
	m_driven_m = 0;
	return true;
}

}  // namespace placerec
