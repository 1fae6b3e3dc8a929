/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>
#include <placerec/verify/GeometricVerifier.h>

#include <vector>

namespace placerec
{
/** A scan as the refinement registers it: in the vehicle frame, thinned to
 * one point per voxel of `voxel_m`. */
std::vector<Eigen::Vector3f> registrationCloud(const LidarCloud& scan, double voxel_m);

/** VerificationOptions::scan_refinement of an accepted verification: ICP
 * of the query scan to the match scan from its T_match_query. Accepted
 * still: the transform and information are ICP's and the reason says
 * "scan-refined"; otherwise `v` is rejected, saying whether the scans did
 * not overlap or ICP moved the transform beyond the correction limits.
 * Returns the scans' overlap after ICP. */
double refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const VerificationOptions& options);

}  // namespace placerec
