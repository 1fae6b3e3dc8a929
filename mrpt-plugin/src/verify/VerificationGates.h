/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/verify/GeometricVerifier.h>

#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

namespace placerec
{
/** The gates every verification of a loop passes, whichever geometry fitted
 * its transform: enough inliers, no rival, the inlier ratio, a plausible
 * translation, roll and pitch, and (`uncertain`: points with covariances)
 * a determined transform. Sets `accepted` and `reason`. */
void applyVerificationGates(VerificationResult& res, const VerificationOptions& options, bool uncertain);

/** d(T q) / d(left perturbation of T) at the moved point p = T q, in
 * (translation, rotation vector) order: [I, -[p]x]. */
Eigen::Matrix<double, 3, 6> movedPointJacobian(const Eigen::Vector3d& p);

/** Whether two matches a and b can both be right under some rigid motion:
 * the distance between the query's two points equals that between the
 * match's two, within 2 * inlier_threshold_m plus three sigma of the four
 * points' errors (`spread2`: the sum of the traces of the four position
 * covariances; 0 without them). A cheap rejection of a RANSAC sample
 * before its model is fitted. */
inline bool keepsRigidDistance(
	const Eigen::Vector3d& query_a, const Eigen::Vector3d& query_b, const Eigen::Vector3d& match_a,
	const Eigen::Vector3d& match_b, double spread2, double inlier_threshold_m)
{
	const double tolerance = 2 * inlier_threshold_m + 3 * std::sqrt(spread2);
	return std::abs((query_b - query_a).norm() - (match_b - match_a).norm()) <= tolerance;
}

/** A RANSAC hypothesis: the matches that support it and its T_match_query. */
using SupportedHypothesis = std::pair<std::vector<size_t>, Eigen::Isometry3d>;

/** The support of `winner`'s best rival among `supported`: the most
 * supported hypothesis farther than rival_distance_m or rival_angle_deg
 * from it whose supporting matches are mostly (two thirds) other matches
 * than the winner's (another pole of a fence, the next tree of an avenue,
 * the facade one window along; a noisy copy of the winner shares its
 * inliers). `matches`: how many matches the hypotheses index. */
size_t bestRivalSupport(
	const std::vector<SupportedHypothesis>& supported, const SupportedHypothesis& winner, size_t matches,
	const VerificationOptions& options);

}  // namespace placerec
