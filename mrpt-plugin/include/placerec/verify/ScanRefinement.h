/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>
#include <placerec/verify/FreeSpace.h>
#include <placerec/verify/GeometricVerifier.h>
#include <placerec/verify/ScanCheck.h>
#include <placerec/verify/ScanRegistration.h>

#include <vector>

namespace placerec
{
/** A scan as the refinement registers it: in the vehicle frame, thinned to
 * one point per voxel of `voxel_m`; with `local_map`, its neighbour sweeps'
 * points (LidarCloud::neighbour_points_sensor) too. */
std::vector<Eigen::Vector3f> registrationCloud(const LidarCloud& scan, double voxel_m, bool local_map = false);

/** registrationCloud with the place it was seen from: the sensor's origin
 * in the vehicle frame, for the free-space check (RayEnds). */
struct RegistrationScan
{
	std::vector<Eigen::Vector3f> points;
	Eigen::Vector3f sensor_origin = Eigen::Vector3f::Zero();
};
RegistrationScan registrationScan(const LidarCloud& scan, double voxel_m, bool local_map = false);

/** The best registration of ICP restarted from the found pose slid along
 * the road (bestSlideRival), when one converged elsewhere. */
struct SlideRival
{
	bool found = false;
	double structure_overlap = 0;
	double distance_m = 0;	///< from the found pose
};

struct ScanRefinementResult
{
	ScanCheck check = ScanCheck::NotRun;
	double overlap = 0;
	/** The weakest translation direction's constraint: the smallest
	 * eigenvalue of the point-to-plane information of the translation (the
	 * rotation marginalised out) per pair of points, i.e. the mean squared
	 * component of the surface normals along that direction (1: every
	 * normal along it; 0: the scans can slide along it freely, as on a
	 * straight road between fences). */
	double weakest_constraint = 0;
	Eigen::Vector3d weakest_direction = Eigen::Vector3d::Zero();
	/** ScanRegistrationResult::structure_overlap. */
	double structure_overlap = 0;
	/** The query's structure points where the match's rays went through,
	 * after ICP (freeSpaceConflicts). */
	FreeSpaceConflicts seen_through;
	SlideRival slide_rival;
	/** The features' translation was sensor-bound (within
	 * VerificationOptions::scan_sensor_bound_m of zero) and ICP moved it
	 * further than scan_max_correction_m: the scans' checks decided. */
	bool features_overruled = false;
};

/** The best rival of `found`'s pose along the road: ICP of `query`
 * restarted from the pose slid every 2 m up to
 * VerificationOptions::scan_rival_search_m each way along the road (the
 * horizontal direction that the fewest of the registration's surface
 * normals point along: the axis of a road lined by hedges or facades), on
 * every 16th point; the converged pose farther than rival_distance_m from
 * the found one whose structure, scored on every point, overlaps most
 * (rivals far below the rejection line are not scored on every point, and
 * the search stops at the first that reaches it). With `match_rays`, a
 * pose that puts more than scan_max_seen_through of the query's structure
 * where the match saw through is no rival: it fails the check the found
 * pose passed.
 * The point-to-plane information only sees how the overlap changes within
 * centimetres of the found pose; a road whose hedges, trees or facades
 * repeat along it overlaps as well metres further on, and ICP from the
 * features' estimate may have stopped at the wrong one. */
SlideRival bestSlideRival(
	const PreparedScan& match, const std::vector<Eigen::Vector3f>& query, const ScanRegistrationResult& found,
	const VerificationOptions& options, const RayEnds* match_rays = nullptr);

/** The weakest translation constraint of a point-to-plane registration
 * from its J^T J (translation, rotation vector order) over `pairs`. */
std::pair<double, Eigen::Vector3d> weakestTranslationConstraint(
	const Eigen::Matrix<double, 6, 6>& hessian, size_t pairs);

/** VerificationOptions::scan_refinement of an accepted verification: ICP
 * of the query scan to the match scan from its T_match_query. Refined:
 * `v`'s transform and information become ICP's and its reason says
 * "scan-refined"; otherwise `v` is rejected, its reason saying whether the
 * scans, or the structure above the road, did not overlap, ICP moved the transform beyond the correction
 * limits (the translation's only where the features' own is not
 * sensor-bound: VerificationOptions::scan_sensor_bound_m), or the registration is degenerate (weakest constraint under
 * scan_min_constraint: ICP may have slid along the road), or ambiguous
 * along the road: a slide rival's structure overlaps within
 * scan_rival_margin of the found pose's, or more (ScanCheck::Degenerate
 * too: the scans cannot say where along the road the loop is). */
ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const RegistrationScan& match,
	const VerificationOptions& options);
/** The same with `match` prepared already (refinementParams(options); a
 * PreparedScanCache's), which it must be of. */
ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const RegistrationScan& match,
	const PreparedScan& prepared, const VerificationOptions& options);
/** The registration parameters of the refinement. */
ScanRegistrationParams refinementParams(const VerificationOptions& options);
/** The same, `match` seen from its vehicle frame's origin. */
ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const VerificationOptions& options);

}  // namespace placerec
