/* Multi-sensor place recognition (placerec). */
#include "SlideRival.h"

#include "MatchesAtPose.h"
#include "PinholeProjection.h"

#include <cmath>
#include <vector>

namespace placerec
{
namespace
{
/** A quarter of a metre: guided matching's window (4 px) is a few
 * centimetres on the near features a slide moves, so a rival a metre step
 * would straddle is missed (rural 202's look-alike one 3.6 m along: 6
 * guided matches at 2 m, 8 at the pose). */
constexpr double kSlideStepM = 0.25;

/** Where the query camera sees each match point at a pose (NaN behind it). */
std::vector<Eigen::Vector2d> pixelsAt(
	const LocatedFeatures& query, const LocatedFeatures& match, const Eigen::Isometry3d& T_match_query)
{
	const PinholeCamera& cam = *query.camera;
	const Eigen::Isometry3d T_camera_match = (T_match_query * Eigen::Isometry3d(cam.T_vehicle_camera)).inverse();
	std::vector<Eigen::Vector2d> out(match.size(), Eigen::Vector2d::Constant(std::nan("")));
	for (size_t j = 0; j < match.size(); j++)
	{
		const Eigen::Vector3d c = T_camera_match * match.positions[j].cast<double>();
		if (c.z() > 0.1) out[j] = pixelOf(cam, c);
	}
	return out;
}

/** The inverse of each pixel's covariance at the pose, as guided matching
 * searches by it (the keypoint's error, its window, and the point's own
 * stereo error as seen); identity behind the camera. */
std::vector<Eigen::Matrix2d> gateInformations(const LocatedFeatures& query, const LocatedFeatures& match,
											  const Eigen::Isometry3d& T_match_query, const VerificationOptions& o)
{
	const PinholeCamera& cam = *query.camera;
	const Eigen::Isometry3d T_camera_match = (T_match_query * Eigen::Isometry3d(cam.T_vehicle_camera)).inverse();
	const bool uncertain = match.covariances.size() == match.size();
	const double base = cam.pixel_sigma_px * cam.pixel_sigma_px + o.guided_window_px * o.guided_window_px / 9.21;
	std::vector<Eigen::Matrix2d> out(match.size(), Eigen::Matrix2d::Identity());
	for (size_t j = 0; j < match.size(); j++)
	{
		const Eigen::Vector3d c = T_camera_match * match.positions[j].cast<double>();
		if (c.z() <= 0.1) continue;
		Eigen::Matrix2d S = base * Eigen::Matrix2d::Identity();
		if (uncertain)
		{
			const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, c);
			const Eigen::Matrix3d R = T_camera_match.linear();
			S += Jp * R * match.covariances[j].cast<double>() * R.transpose() * Jp.transpose();
		}
		out[j] = S.inverse();
	}
	return out;
}

size_t countMoved(const std::vector<std::pair<size_t, size_t>>& pairs, const std::vector<bool>& moved)
{
	size_t n = 0;
	for (const auto& pair : pairs) n += moved[pair.second];
	return n;
}
}  // namespace

ImageSlideRival strongestSlideRival(
	const LocatedFeatures& query, const LocatedFeatures& match, const Eigen::Isometry3d& T_match_query,
	const VerificationOptions& o)
{
	ImageSlideRival best;
	if (!query.camera || o.image_rival_search_m <= 0) return best;
	const auto at_pose = matchesAtPose(query, match, T_match_query, o);
	const auto here = pixelsAt(query, match, T_match_query);
	const auto gate = gateInformations(query, match, T_match_query, o);
	const double first = std::max(1.0, o.rival_distance_m);
	for (double d = first; d <= o.image_rival_search_m + 1e-9; d += kSlideStepM)
		for (double slide : {-d, d})
		{
			Eigen::Isometry3d T = T_match_query;
			T.pretranslate(Eigen::Vector3d(slide, 0, 0));
			const auto there = pixelsAt(query, match, T);
			// Moved: out of twice its search gate at the pose (chi-square 2
			// dof 99%, 9.21, doubled: 4 x 9.21). A far point's depth error
			// spreads its gate along the very direction a slide along the
			// road moves it, and such a point is found from either pose.
			std::vector<bool> moved(match.size(), false);
			for (size_t j = 0; j < match.size(); j++)
			{
				if (!here[j].allFinite() || !there[j].allFinite()) continue;
				const Eigen::Vector2d d = there[j] - here[j];
				moved[j] = d.dot(gate[j] * d) > 4 * 9.21;
			}
			const size_t own = countMoved(at_pose, moved);
			const size_t rival = countMoved(matchesAtPose(query, match, T, o), moved);
			// The rival's share of what both explain: the slide whose
			// matches come nearest to (or beyond) the pose's.
			if (best.slide_m == 0 || double(rival) * double(std::max<size_t>(1, best.at_pose)) >
										 double(best.at_rival) * double(std::max<size_t>(1, own)))
				best = {slide, own, rival};
		}
	return best;
}

}  // namespace placerec
