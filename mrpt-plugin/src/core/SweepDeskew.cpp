/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/Lie/SE.h>
#include <placerec/core/SweepDeskew.h>

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace placerec
{
namespace
{
using mrpt::poses::CPose3D;

/** The vehicle's pose at `t_s`: interpolated, or past an end carried on
 * at the velocity between the two samples there. */
std::optional<CPose3D> vehiclePoseAt(const Trajectory& trajectory, double t_s)
{
	if (const auto p = trajectory.interpolate(t_s, kDeskewMaxGapS)) return CPose3D(*p);
	const auto& poses = trajectory.poses();
	if (poses.size() < 2) return std::nullopt;
	const bool after = t_s > poses.back().timestamp_s;
	const bool before = t_s < poses.front().timestamp_s;
	if (!after && !before) return std::nullopt;  // a gap inside the trajectory
	const StampedPose& near = after ? poses.back() : poses.front();
	const StampedPose& next = after ? poses[poses.size() - 2] : poses[1];
	const double span = near.timestamp_s - next.timestamp_s;  // signed, away from the inside
	const double beyond = t_s - near.timestamp_s;
	if (std::abs(beyond) > kDeskewMaxExtrapolationS || std::abs(span) < 1e-6 ||
	    std::abs(span) > kDeskewMaxGapS)
		return std::nullopt;
	// The motion from the inner sample to the end one, on for `beyond`
	// seconds more at the same rate (MRPT's SE(3) retraction scales the
	// step's translation and rotation: over a twentieth of a second of a
	// tight turn, within millimetres of the arc).
	const CPose3D step = CPose3D(near.pose) - CPose3D(next.pose);
	auto twist = mrpt::poses::Lie::SE<3>::log(step);
	twist *= beyond / span;
	return CPose3D(near.pose) + mrpt::poses::Lie::SE<3>::exp(twist);
}
}  // namespace

SweepDeskew deskewSweep(LidarCloud& cloud, const Trajectory& vehicle_motion)
{
	if (!cloud.awaitsMotionCompensation()) return SweepDeskew::NoFiringTimes;
	const auto reference = vehiclePoseAt(vehicle_motion, cloud.timestamp_s);
	if (!reference) return SweepDeskew::MotionUnknown;
	const CPose3D sensor_on_vehicle(cloud.sensor_pose_on_vehicle);
	// Sensor frame at the reference instant <- world.
	const CPose3D world_to_reference = -(*reference + sensor_on_vehicle);

	// One rigid motion a column: columns fire in order, all rows at once.
	std::vector<Eigen::Matrix<float, 3, 4>> column_motion(cloud.columns);
	for (uint32_t c = 0; c < cloud.columns; c++)
	{
		const double t = cloud.timestamp_s + columnFiringOffsetS(c, cloud.columns, cloud.sweep_duration_s);
		const auto vehicle = vehiclePoseAt(vehicle_motion, t);
		if (!vehicle) return SweepDeskew::MotionUnknown;
		const CPose3D m = world_to_reference + (*vehicle + sensor_on_vehicle);
		Eigen::Matrix<float, 3, 4> T;
		const auto R = m.getRotationMatrix();
		for (int i = 0; i < 3; i++)
		{
			for (int j = 0; j < 3; j++) T(i, j) = float(R(i, j));
			T(i, 3) = float(i == 0 ? m.x() : i == 1 ? m.y() : m.z());
		}
		column_motion[c] = T;
	}
	for (size_t i = 0; i < cloud.size(); i++)
	{
		const auto& T = column_motion[std::min<size_t>(cloud.column[i], cloud.columns - 1)];
		Eigen::Vector3f& p = cloud.points_sensor[i];
		p = T.leftCols<3>() * p + T.col(3);
	}
	cloud.motion_compensated = true;
	return SweepDeskew::Compensated;
}

}  // namespace placerec
