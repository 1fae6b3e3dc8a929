/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/verify/GeometricVerifier.h>

#include <utility>
#include <vector>

namespace placerec
{
/** 2D-3D verification of a stereo loop: the match's triangulated points
 * (its vehicle frame) against where the query's camera saw the same
 * features (LocatedFeatures::pixels). RANSAC over minimal pose sets (P3P)
 * scored by reprojection error (reprojection_threshold_px, widened by each
 * match's pixel covariance at the pose), Levenberg-Marquardt refinement of
 * the reprojection error on the inliers, inliers whose two triangulations
 * agree, then the common gates (enough inliers, plausible pose, determined
 * transform) and the translation profile (VerificationOptions::
 * translation_profile_m: a metre's shift the depths' errors would absorb
 * rejects the loop).
 *
 * Why beside the 3D-3D verification: a feature 40 m away is triangulated
 * to metres along its ray by a 24 cm stereo rig, but seen to a pixel in
 * the image; fitting points to points lets such features pull the pose
 * (measured: vision-only 3D-3D transforms of true revisits were beyond
 * 1 m / 5 degrees in a third of the loops), fitting projections does not.
 * The information is J^T J of the reprojection residuals over the inliers,
 * each scaled by the pixel variance (keypoint error plus the match point's
 * covariance projected into the image), for a left perturbation of
 * T_match_query in (translation, rotation vector) order, carried to
 * MRPT's convention (core/PoseInformation.h). Deterministic for [verification] seed. Needs query.camera. */
VerificationResult verifyByProjection(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
	const VerificationOptions& options);

}  // namespace placerec
