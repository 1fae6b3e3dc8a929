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

/** Relative pose error per distance travelled (as KITTI's odometry
 * benchmark scores it): for every estimate pose i with a ground-truth pose,
 * the first later one j whose ground-truth path from i is at least
 * `segment_m` long; the error of the estimated motion i -> j against the
 * true one, (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j), its translation
 * as a percentage of the path's length and its rotation in degrees per
 * 100 m, averaged over the segments. Free of the alignment the absolute
 * error needs, and blind to where along the drive an error was made: a
 * pose graph that bends the trajectory locally to close a loop shows here
 * and may not in the absolute error. */
struct RelativePoseError
{
	size_t segments = 0;
	double segment_m = 0;
	double translation_percent = 0, rotation_deg_per_100m = 0;
};

/** With no segment the result has `segments` 0 and zero errors. */
RelativePoseError relativePoseError(
	const Trajectory& estimate, const Trajectory& ground_truth, double segment_m = 100.0, double max_gap_s = 1.0);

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
