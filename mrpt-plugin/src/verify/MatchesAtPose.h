/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>
#include <placerec/verify/VerificationOptions.h>

#include <Eigen/Geometry>
#include <utility>
#include <vector>

namespace placerec
{
/** Guided matching: feature matches found where a pose of the query says
 * the match's points appear in the query's image. Each match point is
 * projected into the query camera at `T_match_query`; the query keypoints,
 * located and image-only (LocatedFeatures::image_only_pixels), within the
 * search gate (`guided_window_px`, widened by the point's own covariance as
 * the camera sees it, chi-square 2 dof 99%) are its
 * candidates, and the nearest in descriptor space is its match when it is
 * nearer than `guided_ratio` times the second nearest candidate and
 * within `guided_max_distance` of it (the distance over the two
 * descriptors' mean length). Each query keypoint keeps its nearest match
 * point only. Pairs (query, match); query indices from query.size() on
 * are image-only keypoints (LocatedFeatures::keypointPixel).
 *
 * Why: a revisit 3 - 7 m from the first visit sees its features at other
 * scales, and a scene's repeated texture gives most of them a second
 * nearest descriptor almost as near as the right one somewhere else in
 * the image, so the whole-image ratio test keeps too few for the pose to
 * reach `min_inliers` although the few it keeps fix it; inside a window
 * of a few pixels the repeated texture is not there to compete. */
std::vector<std::pair<size_t, size_t>> matchesAtPose(
	const LocatedFeatures& query, const LocatedFeatures& match, const Eigen::Isometry3d& T_match_query,
	const VerificationOptions& options);

/** `pairs` with those of `more` added whose query keypoint and match point
 * are not paired yet. */
std::vector<std::pair<size_t, size_t>> withNewPairs(
	std::vector<std::pair<size_t, size_t>> pairs, const std::vector<std::pair<size_t, size_t>>& more);

}  // namespace placerec
