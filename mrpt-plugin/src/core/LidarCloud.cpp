/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/LidarCloud.h>

namespace placerec
{
std::vector<Eigen::Vector3f> LidarCloud::pointsInVehicleFrame() const
{
	const mrpt::poses::CPose3D pose(sensor_pose_on_vehicle);
	const Eigen::Matrix3f R = pose.getRotationMatrix().asEigen().cast<float>();
	const Eigen::Vector3f t(float(pose.x()), float(pose.y()), float(pose.z()));
	std::vector<Eigen::Vector3f> out;
	out.reserve(points_sensor.size());
	for (const auto& p : points_sensor) out.emplace_back(R * p + t);
	return out;
}

void LidarCloud::reserve(size_t n, bool with_intensity, bool organised)
{
	points_sensor.reserve(n);
	if (with_intensity) intensity.reserve(n);
	if (organised)
	{
		ring.reserve(n);
		column.reserve(n);
	}
}

}  // namespace placerec
