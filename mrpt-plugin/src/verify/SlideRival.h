/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>
#include <placerec/verify/VerificationOptions.h>

#include <Eigen/Geometry>
#include <cstddef>

namespace placerec
{
/** The strongest rival of a stereo loop's pose along the road, as guided
 * matching sees it. */
struct ImageSlideRival
{
	/** Slide along the match vehicle's x axis (metres; 0: none tried). */
	double slide_m = 0;
	/** Guided matches of the points the slide moves in the image, at the
	 * loop's pose and at the slid one. */
	size_t at_pose = 0, at_rival = 0;
};

/** Guided matching (matchesAtPose) at `T_match_query` and at that pose slid
 * every quarter metre from `rival_distance_m` to `image_rival_search_m` each way
 * along the match vehicle's forward axis (the road). Counted are the match
 * points whose projection the slide moves out of twice their search gate at
 * the pose: far points, and points whose stereo depth is uncertain along
 * the line a slide moves them on, match wherever the camera stands a few
 * metres along, and say nothing of where it is. Returns the slide whose count is highest.
 *
 * Why: a row of like bushes or fence posts a few metres apart gives each
 * feature a look-alike one period along, and the features of one frame can
 * all pair with the next period's in the other (held-out rural 202 at the
 * continuous-heading simulator: 14 inliers, both ways agreeing within
 * 0.16 m, the pose 3.6 m from the truth, along the road). Then the true
 * pose explains the scene as well as the found one, and the frames cannot
 * say which is right. */
ImageSlideRival strongestSlideRival(
	const LocatedFeatures& query, const LocatedFeatures& match, const Eigen::Isometry3d& T_match_query,
	const VerificationOptions& options);

}  // namespace placerec
