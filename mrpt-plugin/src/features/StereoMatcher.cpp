/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/NearestTwo.h>
#include <placerec/features/StereoMatcher.h>

#include <algorithm>
#include <cmath>

namespace placerec
{
std::vector<StereoPoint> matchStereo(
	const StereoPair& pair, const SiftFeatures& left, const SiftFeatures& right, const SiftOptions& options)
{
	std::vector<StereoPoint> out;
	if (left.size() == 0 || right.size() == 0 || pair.fx <= 0 || pair.baseline_m <= 0) return out;

	// Right features by row, so each left feature scans only its band.
	std::vector<size_t> by_row(right.size());
	for (size_t i = 0; i < by_row.size(); i++) by_row[i] = i;
	std::sort(by_row.begin(), by_row.end(),
			  [&](size_t a, size_t b) { return right.keypoints[a].pt.y < right.keypoints[b].pt.y; });

	const mrpt::poses::CPose3D cam(pair.left_camera_pose_on_vehicle);
	const Eigen::Matrix3d R = cam.getRotationMatrix().asEigen();
	const float tol = float(options.row_tolerance_px);
	for (size_t i = 0; i < left.size(); i++)
	{
		const cv::Point2f pl = left.keypoints[i].pt;
		const auto lo = std::lower_bound(by_row.begin(), by_row.end(), pl.y - tol,
										 [&](size_t r, float y) { return right.keypoints[r].pt.y < y; });
		NearestTwo nearest;
		for (auto it = lo; it != by_row.end() && right.keypoints[*it].pt.y <= pl.y + tol; ++it)
		{
			const float d = pl.x - right.keypoints[*it].pt.x;
			if (d < options.min_disparity_px || d > options.max_disparity_px) continue;
			nearest.offer((left.descriptors.row(Eigen::Index(i)) - right.descriptors.row(Eigen::Index(*it))).norm(), *it);
		}
		const float best = nearest.best, second = nearest.second;
		const size_t best_j = nearest.arg;
		if (!std::isfinite(best) || (std::isfinite(second) && best >= options.stereo_ratio * second)) continue;

		StereoPoint s;
		s.left_index = i;
		s.disparity_px = pl.x - right.keypoints[best_j].pt.x;
		const double Z = pair.fx * pair.baseline_m / s.disparity_px;
		s.point_camera = Eigen::Vector3f(
			float((pl.x - pair.cx) * Z / pair.fx), float((pl.y - pair.cy) * Z / pair.fy), float(Z));
		double vx, vy, vz;
		cam.composePoint(s.point_camera.x(), s.point_camera.y(), s.point_camera.z(), vx, vy, vz);
		s.point_vehicle = Eigen::Vector3f(float(vx), float(vy), float(vz));
		// d(X, Y, Z) / d(u, v, disparity): X = (u - cx) Z / fx, Y = (v - cy) Z / fy, Z = fx b / d.
		const double X = s.point_camera.x(), Y = s.point_camera.y(), d = s.disparity_px;
		Eigen::Matrix3d J;
		J << Z / pair.fx, 0, -X / d, 0, Z / pair.fy, -Y / d, 0, 0, -Z / d;
		const double su2 = options.keypoint_sigma_px * options.keypoint_sigma_px;
		const Eigen::Matrix3d pixels = Eigen::Vector3d(su2, su2, 2 * su2).asDiagonal();
		s.covariance_vehicle = (R * J * pixels * J.transpose() * R.transpose()).cast<float>();
		out.push_back(s);
	}
	return out;
}

}  // namespace placerec
