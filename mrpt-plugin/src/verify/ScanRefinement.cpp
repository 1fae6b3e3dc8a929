/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/verify/ScanRefinement.h>
#include <placerec/verify/ScanRegistration.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <tuple>

namespace placerec
{
namespace
{
/** A structure point is where the match saw through when every return
 * around its direction is this much farther (metres, plus a share of its
 * range): ICP leaves aligned scans centimetres apart, but leaves and far
 * facades are sampled at different depths by two scans. */
constexpr double kSeenThroughMarginM = 1.0, kSeenThroughMarginPerM = 0.05;

/** The query's structure points, moved by `T_match_query`, where the match
 * saw through: one test for the found pose and for its slide rivals. */
FreeSpaceConflicts seenThroughAt(
	const RayEnds& match_rays, const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& T_match_query,
	double structure_height_m, const VerificationOptions& o)
{
	MovableSize movable;
	movable.length_m = o.scan_movable_length_m;
	movable.height_m = o.scan_movable_height_m;
	return freeSpaceConflicts(
		match_rays, query, T_match_query, structure_height_m, kSeenThroughMarginM, kSeenThroughMarginPerM, movable);
}
}  // namespace

std::vector<Eigen::Vector3f> registrationCloud(const LidarCloud& scan, double voxel_m, bool local_map)
{
	return registrationScan(scan, voxel_m, local_map).points;
}

RegistrationScan registrationScan(const LidarCloud& scan, double voxel_m, bool local_map)
{
	const mrpt::poses::CPose3D sensor(scan.sensor_pose_on_vehicle);
	std::vector<Eigen::Vector3f> vehicle;
	vehicle.reserve(scan.points_sensor.size() + (local_map ? scan.neighbour_points_sensor.size() : 0));
	auto add = [&](const std::vector<Eigen::Vector3f>& points) {
		for (const auto& p : points)
		{
			double x, y, z;
			sensor.composePoint(p.x(), p.y(), p.z(), x, y, z);
			vehicle.emplace_back(float(x), float(y), float(z));
		}
	};
	add(scan.points_sensor);
	if (local_map) add(scan.neighbour_points_sensor);
	RegistrationScan out;
	out.points = voxelThin(vehicle, voxel_m);
	const auto& t = scan.sensor_pose_on_vehicle;
	out.sensor_origin = Eigen::Vector3f(float(t.x), float(t.y), float(t.z));
	return out;
}

std::pair<double, Eigen::Vector3d> weakestTranslationConstraint(
	const Eigen::Matrix<double, 6, 6>& H, size_t pairs)
{
	if (pairs == 0) return {0.0, Eigen::Vector3d::UnitX()};
	// The translation's information with the rotation marginalised out
	// (Schur complement): a slide that a small rotation can absorb is no
	// constraint.
	const Eigen::Matrix3d Htt = H.topLeftCorner<3, 3>(), Htr = H.topRightCorner<3, 3>(), Hrr = H.bottomRightCorner<3, 3>();
	const Eigen::Matrix3d marginal = Htt - Htr * Hrr.ldlt().solve(Htr.transpose());
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(marginal);
	return {std::max(0.0, eig.eigenvalues()(0)) / double(pairs), eig.eigenvectors().col(0)};
}

SlideRival bestSlideRival(
	const PreparedScan& match, const std::vector<Eigen::Vector3f>& query, const ScanRegistrationResult& found,
	const VerificationOptions& o, const RayEnds* match_rays)
{
	SlideRival best;
	if (o.scan_rival_search_m <= 0 || found.pairs == 0) return best;
	// The road: the horizontal direction the fewest surface normals point
	// along (the horizontal block of sum n n^T). The weakest direction with
	// the rotation marginalised out leans off the road where a small turn
	// absorbs part of a slide, and a slide along it leaves the hedges.
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> horizontal(found.hessian.topLeftCorner<2, 2>());
	const Eigen::Vector3d along(horizontal.eigenvectors()(0, 0), horizontal.eigenvectors()(1, 0), 0.0);
	// ICP restarted every 2 m along the road (within ICP's 1.5 m reach of
	// any local optimum between), on every 16th point with 10 iterations:
	// a fiftieth of a 30-iteration registration's cost, and still a
	// thousand points or more. A rival whose sparse structure overlap comes within 0.1 of the
	// rejection line is scored on every point, as the found pose was; the
	// first to cross it ends the search.
	constexpr double kStep = 2.0;
	constexpr size_t kEvery = 16;
	constexpr int kIterations = 10;
	std::vector<Eigen::Vector3f> sparse;
	sparse.reserve(query.size() / kEvery + 1);
	for (size_t i = 0; i < query.size(); i += kEvery) sparse.push_back(query[i]);
	const double line = found.structure_overlap - o.scan_rival_margin;
	const double sparse_line = match.overlapAt(sparse, found.T_match_query).structure_overlap - o.scan_rival_margin;
	for (double s = kStep; s <= o.scan_rival_search_m + 1e-9; s += kStep)
		for (const double sign : {-1.0, 1.0})
		{
			const ScanRegistrationResult r =
				match.align(sparse, Eigen::Translation3d(sign * s * along) * found.T_match_query, kIterations, 1);
			if (!r.converged || r.structure_overlap < sparse_line - 0.1) continue;
			const double apart = (found.T_match_query.inverse() * r.T_match_query).translation().norm();
			// ICP that fell back onto the found pose is no rival.
			if (apart <= o.rival_distance_m) continue;
			const ScanOverlap at = match.overlapAt(query, r.T_match_query);
			if (at.overlap < o.scan_min_overlap) continue;
			if (match_rays &&
				seenThroughAt(*match_rays, query, r.T_match_query, match.params().structure_height_m, o)
						.fraction() > o.scan_max_seen_through)
				continue;
			if (!best.found || at.structure_overlap > best.structure_overlap)
				best = {true, at.structure_overlap, apart};
			if (best.structure_overlap >= line) return best;
		}
	return best;
}

ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const VerificationOptions& o)
{
	RegistrationScan scan;
	scan.points = match;
	return refineWithScanRegistration(v, query, scan, o);
}

ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const RegistrationScan& match_scan,
	const VerificationOptions& o)
{
	const PreparedScan prepared(match_scan.points, refinementParams(o));
	return refineWithScanRegistration(v, query, match_scan, prepared, o);
}

ScanRegistrationParams refinementParams(const VerificationOptions& o)
{
	ScanRegistrationParams params;
	params.structure_spacing_rad = o.scan_sample_spacing_deg * M_PI / 180;
	// Most refinements at sensor rate are of wrong candidates, each a whole
	// ICP: a quarter of the query's points while the pose is found.
	params.coarse_stride = 4;
	return params;
}

ScanRefinementResult refineWithScanRegistration(
	VerificationResult& v, const std::vector<Eigen::Vector3f>& query, const RegistrationScan& match_scan,
	const PreparedScan& prepared, const VerificationOptions& o)
{
	const std::vector<Eigen::Vector3f>& match = match_scan.points;
	const ScanRegistrationParams& params = prepared.params();
	ScanRefinementResult out;
	const Eigen::Isometry3d initial = toIsometry(v.T_match_query);
	const ScanRegistrationResult reg = prepared.align(query, initial);
	const Eigen::Isometry3d correction = initial.inverse() * reg.T_match_query;
	const double moved_m = correction.translation().norm();
	const double turned_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180 / M_PI;
	// Features at zero offset that the scans move metres away matched the
	// sensor's sampling pattern, not the place (scan_sensor_bound_m).
	const double features_m = initial.translation().norm();
	const bool sensor_bound = features_m <= o.scan_sensor_bound_m;
	out.features_overruled = sensor_bound && moved_m > o.scan_max_correction_m;
	out.overlap = reg.overlap;
	out.structure_overlap = reg.structure_overlap;
	std::tie(out.weakest_constraint, out.weakest_direction) = weakestTranslationConstraint(reg.hessian, reg.pairs);
	// Where the match's rays went through: only once the structure
	// overlaps (most refinements at sensor rate are of wrong candidates).
	std::optional<RayEnds> match_rays;
	auto seenThrough = [&] {
		match_rays.emplace(match, match_scan.sensor_origin);
		out.seen_through = seenThroughAt(*match_rays, query, reg.T_match_query, params.structure_height_m, o);
		return out.seen_through.fraction();
	};
	char why[256];
	if (!reg.converged || reg.overlap < o.scan_min_overlap)
	{
		out.check = ScanCheck::NoOverlap;
		std::snprintf(why, sizeof why, "scans do not overlap (%.2f after ICP)", reg.overlap);
	}
	else if (reg.structure_overlap < o.scan_min_structure_overlap)
	{
		out.check = ScanCheck::NoOverlap;
		std::snprintf(why, sizeof why, "scenes differ (structure overlap %.2f after ICP, road included %.2f)",
					  reg.structure_overlap, reg.overlap);
	}
	else if (seenThrough() > o.scan_max_seen_through)
	{
		out.check = ScanCheck::NoOverlap;
		std::snprintf(why, sizeof why,
					  "scenes differ (%.1f%% of the structure where the match saw through, %.1f%% with things the size "
					  "of a car or person, structure overlap %.2f)",
					  100 * out.seen_through.fraction(), 100 * out.seen_through.fractionWithMovable(),
					  reg.structure_overlap);
	}
	else if (out.weakest_constraint < o.scan_min_constraint)
	{
		out.check = ScanCheck::Degenerate;
		std::snprintf(
			why, sizeof why, "scan registration degenerate (constraint %.4f along %.2f %.2f %.2f)",
			out.weakest_constraint, out.weakest_direction.x(), out.weakest_direction.y(), out.weakest_direction.z());
	}
	else if (turned_deg > o.scan_max_correction_deg || (moved_m > o.scan_max_correction_m && !sensor_bound))
	{
		out.check = ScanCheck::Disagrees;
		std::snprintf(
			why, sizeof why, "scans disagree with the features (ICP moved %.2f m, %.1f deg)", moved_m, turned_deg);
	}
	else if (reg.T_match_query.translation().norm() > o.max_translation_m)
	{
		// The features' estimate was inside the place radius, the scans put
		// the earlier pose outside it: not this place, however well the
		// scans agree.
		out.check = ScanCheck::Refined;
		std::snprintf(why, sizeof why, "translation too large after scan refinement (%.2f m)",
					  reg.T_match_query.translation().norm());
	}
	else if ((out.slide_rival = bestSlideRival(prepared, query, reg, o, match_rays ? &*match_rays : nullptr)).found &&
			 out.slide_rival.structure_overlap >= reg.structure_overlap - o.scan_rival_margin)
	{
		out.check = ScanCheck::Degenerate;
		std::snprintf(why, sizeof why,
					  "scans ambiguous along the road (structure overlap %.2f, %.2f with the pose slid %.1f m)",
					  reg.structure_overlap, out.slide_rival.structure_overlap, out.slide_rival.distance_m);
	}
	else
	{
		out.check = ScanCheck::Refined;
		v.T_match_query = toTPose(reg.T_match_query);
		// Floored at 2 cm, as the features' residuals are at 1 cm.
		const double sigma = std::max(reg.rms_m, 0.02);
		v.information = mrptLoopInformation(reg.hessian / (sigma * sigma), reg.T_match_query);
		if (out.slide_rival.found)
			std::snprintf(why, sizeof why,
						  "accepted (scan-refined, overlap %.2f, structure %.2f, seen through %.3f (%.3f), constraint %.3f, "
						  "slid %.1f m: %.2f",
						  reg.overlap, reg.structure_overlap, out.seen_through.fraction(),
						  out.seen_through.fractionWithMovable(), out.weakest_constraint,
						  out.slide_rival.distance_m, out.slide_rival.structure_overlap);
		else
			std::snprintf(why, sizeof why,
						  "accepted (scan-refined, overlap %.2f, structure %.2f, seen through %.3f (%.3f), constraint %.3f",
						  reg.overlap, reg.structure_overlap, out.seen_through.fraction(),
						  out.seen_through.fractionWithMovable(), out.weakest_constraint);
		v.reason = why;
		if (v.guided_matches > 0) v.reason += ", guided matches " + std::to_string(v.guided_matches);
		if (out.features_overruled)
		{
			std::snprintf(why, sizeof why, ", features at %.2f m sensor-bound: ICP moved %.2f m", features_m, moved_m);
			v.reason += why;
		}
		v.reason += ")";
		return out;
	}
	v.accepted = false;
	v.reason = why;
	return out;
}

}  // namespace placerec
