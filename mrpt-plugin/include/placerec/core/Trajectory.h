/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>

#include <optional>
#include <vector>

namespace placerec
{
/** A pose at a time: T_world_vehicle at `timestamp_s` (seconds). */
struct StampedPose
{
	double timestamp_s = 0;
	mrpt::math::TPose3D pose;
};

/** A time-ordered trajectory (odometry, GPS in ENU, or ground truth). */
class Trajectory
{
   public:
	/** Appends a pose; throws std::invalid_argument if time goes back. */
	void append(double timestamp_s, const mrpt::math::TPose3D& pose);

	const std::vector<StampedPose>& poses() const { return m_poses; }
	size_t size() const { return m_poses.size(); }
	bool empty() const { return m_poses.empty(); }

	/** The pose at `t_s` (a sample's own pose within a microsecond of its time),
	 * else interpolated (linear position, spherical rotation)
	 * between the two samples around it; nullopt outside the trajectory's
	 * span, or when the nearest samples are more than `max_gap_s` apart. */
	std::optional<mrpt::math::TPose3D> interpolate(
		double t_s, double max_gap_s = 1e9) const;

	/** interpolate(t_s, max_gap_s), and just outside the span, within
	 * `max_gap_s` of its first or last sample, that end's pose: odometry
	 * runs a little behind or ahead of the sensors in a rawlog, and a frame
	 * there still needs a pose (the detector's odometry gate, the pose
	 * graph's node, MRPT's graph-SLAM anchor). */
	std::optional<mrpt::math::TPose3D> poseNear(double t_s, double max_gap_s) const;

   private:
	std::vector<StampedPose> m_poses;
};

}  // namespace placerec
