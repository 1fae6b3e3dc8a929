/* Multi-sensor place recognition (placerec). */
#include "InlierTruth.h"

#include <cmath>
#include <limits>

namespace placerec
{
namespace
{
/** Distance in pixels from `pixel` to where the camera sees the camera-frame point `p`; infinite behind it. */
double reprojectionPx(const PinholeCamera& c, const Eigen::Vector3d& p, const Eigen::Vector2f& pixel)
{
	if (p.z() <= 0.1) return std::numeric_limits<double>::infinity();
	return std::hypot(c.fx * p.x() / p.z() + c.cx - pixel.x(), c.fy * p.y() / p.z() + c.cy - pixel.y());
}
}  // namespace

std::vector<InlierTruth> classifyAgainstTruth(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
	const Eigen::Isometry3d& T_match_query_truth)
{
	std::vector<InlierTruth> out;
	if (!query.camera || !match.camera) return std::vector<InlierTruth>(pairs.size(), InlierTruth::Wrong);
	const PinholeCamera& cam = *match.camera;
	const Eigen::Isometry3d T_vc(query.camera->T_vehicle_camera);
	// The query camera in the match camera's frame: X_m = R X_q + t.
	const Eigen::Isometry3d T_mc_qc = T_vc.inverse() * T_match_query_truth * T_vc;
	const Eigen::Matrix3d R = T_mc_qc.rotation();
	const Eigen::Vector3d t = T_mc_qc.translation();
	Eigen::Matrix3d tx;
	tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
	Eigen::Matrix3d K;
	K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
	// The fundamental matrix: a query pixel's epipolar line in the match image.
	const Eigen::Matrix3d F = K.inverse().transpose() * tx * R * K.inverse();
	for (const auto& [qi, mi] : pairs)
	{
		const Eigen::Vector2f& qp = query.keypointPixel(qi);
		const Eigen::Vector2f& mp = match.pixels[mi];
		double best = reprojectionPx(cam, T_mc_qc.inverse() * (T_vc.inverse() * match.positions[mi].cast<double>()), qp);
		if (qi < query.size())
			best = std::min(best, reprojectionPx(cam, T_mc_qc * (T_vc.inverse() * query.positions[qi].cast<double>()), mp));
		const Eigen::Vector3d line = F * Eigen::Vector3d(qp.x(), qp.y(), 1);
		const double norm = std::hypot(line.x(), line.y());
		const double epipolar =
			norm > 0 ? std::abs(line.dot(Eigen::Vector3d(mp.x(), mp.y(), 1))) / norm : std::numeric_limits<double>::infinity();
		out.push_back(best <= kInlierTruthTolerancePx	   ? InlierTruth::Reprojects
					  : epipolar <= kInlierTruthTolerancePx ? InlierTruth::OnEpipolarLine
															: InlierTruth::Wrong);
	}
	return out;
}

}  // namespace placerec
