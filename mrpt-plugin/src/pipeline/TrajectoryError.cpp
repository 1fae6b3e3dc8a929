/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/verify/GeometricVerifier.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace placerec
{
TrajectoryError absoluteTrajectoryError(const Trajectory& estimate, const Trajectory& ground_truth, double max_gap_s)
{
	std::vector<Eigen::Vector3d> est, gt;
	for (const auto& p : estimate.poses())
		if (const auto g = ground_truth.interpolate(p.timestamp_s, max_gap_s))
		{
			est.emplace_back(p.pose.x, p.pose.y, p.pose.z);
			gt.emplace_back(g->x, g->y, g->z);
		}
	TrajectoryError out;
	out.poses = est.size();
	if (est.size() < 3) return out;
	const Eigen::Isometry3d T = fitRigidTransform(est, gt);
	double sum2 = 0;
	for (size_t i = 0; i < est.size(); i++)
	{
		const double e = (T * est[i] - gt[i]).norm();
		sum2 += e * e;
		out.max_m = std::max(out.max_m, e);
	}
	out.rmse_m = std::sqrt(sum2 / double(est.size()));
	return out;
}

RelativePoseError relativePoseError(
	const Trajectory& estimate, const Trajectory& ground_truth, double segment_m, double max_gap_s)
{
	using mrpt::poses::CPose3D;
	std::vector<CPose3D> est, gt;
	for (const auto& p : estimate.poses())
		if (const auto g = ground_truth.interpolate(p.timestamp_s, max_gap_s))
		{
			est.emplace_back(p.pose);
			gt.emplace_back(*g);
		}
	std::vector<double> along(gt.size(), 0.0);  // ground-truth path length from the first pose
	for (size_t i = 1; i < gt.size(); i++) along[i] = along[i - 1] + gt[i].distanceTo(gt[i - 1]);
	RelativePoseError out;
	out.segment_m = segment_m;
	double translation = 0, rotation = 0;
	size_t j = 0;
	for (size_t i = 0; i < gt.size(); i++)
	{
		j = std::max(j, i + 1);
		while (j < gt.size() && along[j] - along[i] < segment_m) j++;
		if (j >= gt.size()) break;
		const double length = along[j] - along[i];
		const CPose3D error = (est[j] - est[i]) - (gt[j] - gt[i]);
		const Eigen::AngleAxisd angle(error.getRotationMatrix().asEigen());
		translation += 100.0 * error.norm() / length;
		rotation += std::abs(angle.angle()) * 180 / M_PI * 100.0 / length;
		out.segments++;
	}
	if (out.segments > 0)
	{
		out.translation_percent = translation / double(out.segments);
		out.rotation_deg_per_100m = rotation / double(out.segments);
	}
	return out;
}

}  // namespace placerec

namespace placerec
{
LoopTruth loopAgainstGroundTruth(
	const Trajectory& gt, double query_s, double match_s, const mrpt::math::TPose3D& T_match_query)
{
	LoopTruth out;
	const auto q = gt.interpolate(query_s, 1.0), m = gt.interpolate(match_s, 1.0);
	if (!q || !m) return out;
	out.known = true;
	const mrpt::poses::CPose3D Tq(*q), Tm(*m);
	out.distance_m = Tq.distanceTo(Tm);
	// The residual transform: identity when the estimate is exact.
	const mrpt::poses::CPose3D error = mrpt::poses::CPose3D(T_match_query) - (Tq - Tm);
	out.translation_error_m = error.norm();
	const Eigen::AngleAxisd aa(error.getRotationMatrix().asEigen());
	out.rotation_error_deg = std::abs(aa.angle()) * 180 / M_PI;
	return out;
}

}  // namespace placerec
