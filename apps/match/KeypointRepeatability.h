/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>

#include <Eigen/Geometry>

#include <cstddef>
#include <utility>
#include <vector>

namespace placerec
{
/** Where a pair of lidar frames stands against a known T_match_query (a
 * simulated drive's ground truth): whether the two frames found the same
 * salient points, whether their descriptors tell those points apart, and
 * whether the ratio-test matches are among them. A revisit rejected for
 * too few inliers is lost either at the keypoints (few repeated) or at the
 * descriptors (repeated, but another point's descriptor is nearer). */
struct KeypointRepeatability
{
	/** Query points with a match point within the tolerance under the truth. */
	size_t repeated = 0;
	/** ... of them, those whose nearest match descriptor is such a point. */
	size_t nearest_is_same = 0;
	/** ... of them, those in a ratio-test match at all. */
	size_t matched = 0;
	/** The ratio-test matches, and those that pair the same point. */
	size_t matches = 0;
	size_t matches_true = 0;
};

KeypointRepeatability keypointRepeatability(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& matches,
	const Eigen::Isometry3d& T_match_query_truth, double tolerance_m);

}  // namespace placerec
