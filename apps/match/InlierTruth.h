/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>

#include <Eigen/Geometry>

#include <utility>
#include <vector>

namespace placerec
{
/** How a stereo inlier match stands against a known T_match_query (a
 * simulated drive's ground truth). */
enum class InlierTruth
{
	/** One frame's triangulated point, moved by the truth, lands on the
	 * other frame's keypoint: the same scene point, its depth right. */
	Reprojects,
	/** On the truth's epipolar line but not at its point: the same scene
	 * point seen with a wrong stereo depth, or a look-alike a slide along
	 * the line away (a forward camera's epipolar lines run along the road). */
	OnEpipolarLine,
	/** Off the epipolar line: not the same scene point. */
	Wrong,
};

/** Within this many pixels of the truth's point or line. */
constexpr double kInlierTruthTolerancePx = 3.0;

/** Each (query keypoint, match feature) pair against the truth. Both
 * frames' features come from the same camera (LocatedFeatures::camera). */
std::vector<InlierTruth> classifyAgainstTruth(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
	const Eigen::Isometry3d& T_match_query_truth);

}  // namespace placerec
