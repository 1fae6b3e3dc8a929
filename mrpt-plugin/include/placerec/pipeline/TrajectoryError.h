/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <placerec/core/Trajectory.h>

#include <cstddef>

namespace placerec
{
/** Absolute trajectory error (Sturm et al.'s ATE, as the TUM benchmark
 * computes it): the estimate's positions, at the times where the ground
 * truth can be interpolated, rigidly aligned to the ground truth's
 * (closed-form least squares, no scale), then the RMS and the largest of the
 * remaining position differences. */
struct TrajectoryError
{
	size_t poses = 0;  ///< estimate poses with a ground-truth pose
	double rmse_m = 0, max_m = 0;
};

/** With fewer than three matched poses the result has `poses` < 3 and zero
 * errors. */
TrajectoryError absoluteTrajectoryError(
	const Trajectory& estimate, const Trajectory& ground_truth, double max_gap_s = 1.0);

}  // namespace placerec

namespace placerec
{
/** A loop (query frame at `query_s`, match frame at `match_s`, with the
 * estimated T_match_query) against the ground truth. */
struct LoopTruth
{
	bool known = false;	 ///< both times have a ground-truth pose
	double distance_m = 0;	///< between the two vehicle positions
	/** Of the estimated T_match_query against the true one. */
	double translation_error_m = 0, rotation_error_deg = 0;

	/** The acceptance criterion of the issue tracker's main job: a loop is
	 * false when the places are more than `max_distance_m` apart or the
	 * transform is off by more than `max_translation_error_m` or
	 * `max_rotation_error_deg`. */
	bool isTrue(double max_distance_m = 10, double max_translation_error_m = 1, double max_rotation_error_deg = 5) const
	{
		return known && distance_m <= max_distance_m && translation_error_m <= max_translation_error_m &&
			   rotation_error_deg <= max_rotation_error_deg;
	}
};

LoopTruth loopAgainstGroundTruth(
	const Trajectory& ground_truth, double query_s, double match_s, const mrpt::math::TPose3D& T_match_query);

}  // namespace placerec
