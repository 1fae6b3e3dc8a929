/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/verify/ScanRefinement.h>
#include <placerec/verify/ScanRegistration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace placerec
{
std::vector<Eigen::Vector3f> registrationCloud(const LidarCloud& scan, double voxel_m)
{
	const mrpt::poses::CPose3D sensor(scan.sensor_pose_on_vehicle);
	std::vector<Eigen::Vector3f> vehicle;
	vehicle.reserve(scan.points_sensor.size());
	for (const auto& p : scan.points_sensor)
	{
		double x, y, z;
		sensor.composePoint(p.x(), p.y(), p.z(), x, y, z);
		vehicle.emplace_back(float(x), float(y), float(z));
	}
	return voxelThin(vehicle, voxel_m);
}

double refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const VerificationOptions& o)
{
	const Eigen::Isometry3d initial = toIsometry(v.T_match_query);
	const ScanRegistrationResult reg = registerScans(query, match, initial);
	const Eigen::Isometry3d correction = initial.inverse() * reg.T_match_query;
	const double moved_m = correction.translation().norm();
	const double turned_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180 / M_PI;
	char why[160];
	if (!reg.converged || reg.overlap < o.scan_min_overlap)
	{
		std::snprintf(why, sizeof why, "scans do not overlap (%.2f after ICP)", reg.overlap);
		v.accepted = false;
		v.reason = why;
		return reg.overlap;
	}
	if (moved_m > o.scan_max_correction_m || turned_deg > o.scan_max_correction_deg)
	{
		std::snprintf(
			why, sizeof why, "scans disagree with the features (ICP moved %.2f m, %.1f deg)", moved_m, turned_deg);
		v.accepted = false;
		v.reason = why;
		return reg.overlap;
	}
	v.T_match_query = toTPose(reg.T_match_query);
	// Floored at 2 cm, as the features' residuals are at 1 cm.
	const double sigma = std::max(reg.rms_m, 0.02);
	v.information = toMrptInformation(reg.hessian / (sigma * sigma));
	std::snprintf(why, sizeof why, "accepted (scan-refined, overlap %.2f)", reg.overlap);
	v.reason = why;
	return reg.overlap;
}

}  // namespace placerec
