/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/NearestTwo.h>
#include <placerec/features/StereoMatcher.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace placerec
{
namespace
{
/** Feature indices sorted by image row, so a band is a contiguous range. */
std::vector<size_t> byRow(const SiftFeatures& f)
{
	std::vector<size_t> order(f.size());
	for (size_t i = 0; i < order.size(); i++) order[i] = i;
	std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return f.keypoints[a].pt.y < f.keypoints[b].pt.y; });
	return order;
}

/** The feature of `other` on `self[i]`'s row (+- tol) whose descriptor is
 * nearest among those whose disparity is in range, when it passes Lowe's
 * ratio test. `sign`: +1 when `self` is the left image (disparity = x_self
 * - x_other), -1 when it is the right one. */
std::optional<size_t> bestInBand(const SiftFeatures& self, size_t i, const SiftFeatures& other,
								 const std::vector<size_t>& other_by_row, float tol, const SiftOptions& o, int sign)
{
	const cv::KeyPoint& k = self.keypoints[i];
	const auto lo = std::lower_bound(other_by_row.begin(), other_by_row.end(), k.pt.y - tol,
									 [&](size_t r, float y) { return other.keypoints[r].pt.y < y; });
	NearestTwo nearest;
	for (auto it = lo; it != other_by_row.end() && other.keypoints[*it].pt.y <= k.pt.y + tol; ++it)
	{
		const float d = float(sign) * (k.pt.x - other.keypoints[*it].pt.x);
		if (d < o.min_disparity_px || d > o.max_disparity_px) continue;
		nearest.offer((self.descriptors.row(Eigen::Index(i)) - other.descriptors.row(Eigen::Index(*it))).norm(), *it);
	}
	if (!nearest.found() || (std::isfinite(nearest.second) && nearest.best >= o.stereo_ratio * nearest.second))
		return std::nullopt;
	return nearest.arg;
}
}  // namespace

std::vector<StereoPoint> matchStereo(
	const StereoPair& pair, const SiftFeatures& left, const SiftFeatures& right, const SiftOptions& options)
{
	std::vector<StereoPoint> out;
	if (left.size() == 0 || right.size() == 0 || pair.fx <= 0 || pair.baseline_m <= 0) return out;

	const float tol = float(options.row_tolerance_px);
	const std::vector<size_t> right_by_row = byRow(right), left_by_row = byRow(left);
	const mrpt::poses::CPose3D cam(pair.left_camera_pose_on_vehicle);
	const Eigen::Matrix3d R = cam.getRotationMatrix().asEigen();
	for (size_t i = 0; i < left.size(); i++)
	{
		const std::optional<size_t> chosen = bestInBand(left, i, right, right_by_row, tol, options, +1);
		if (!chosen) continue;
		const size_t best_j = *chosen;
		// Mutual: the chosen right feature, searching its own row the same
		// way, must come back to this left one.
		if (options.stereo_mutual && bestInBand(right, best_j, left, left_by_row, tol, options, -1) != i) continue;
		const cv::Point2f pl = left.keypoints[i].pt;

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
