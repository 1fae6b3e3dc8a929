/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/CMatrixFixed.h>

#include <Eigen/Geometry>

namespace placerec
{
/** How one loop's two 2D-3D estimates agree, and what they say together.
 *
 * Why: each way of a 2D-3D verification rests on one frame's stereo
 * depths (the match's points into the query's image, then the query's into
 * the match's), so their gap measures how far one frame's depths pull the
 * pose. When the gap is too large for either way to be taken as it is,
 * the pose half way between them is within half the gap of the better
 * way, whichever that is, and its information has to admit the gap. It is
 * not weighted by the ways' informations, because those are not to be
 * trusted with it: the gap's Mahalanobis distance in the two ways'
 * covariances checks those covariances: on simulated revisits whose mean
 * was 0.1 - 0.3 m from the truth it measured 10 - 900, so the ways'
 * informations are overconfident by one to two orders in variance
 * (share/doc/recall-at-full-precision.md, "Two ways apart"). */
struct TwoWayAgreement
{
	/** The gap T_match_query * T_query_match, which is the identity when
	 * the two ways agree. */
	double apart_m = 0, apart_deg = 0;
	/** e^T S^-1 e of that gap (MRPT's right-perturbation convention,
	 * translation then rotation vector), S the two ways' covariances
	 * summed: chi-square with 6 degrees of freedom if the ways' errors
	 * were independent and their informations honest (reported in the
	 * loop's reason, not gated on). */
	double squared_mahalanobis = 0;
	/** The pose half way between the two ways, as T_match_query, and its
	 * information in MRPT's convention: the two ways share their matches,
	 * so it is credited the mean of their informations (not their sum),
	 * and the gap's half is added to its covariance along the gap. */
	Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
	mrpt::math::CMatrixDouble66 mean_information;
};

/** `forward`: T_match_query with its information; `back`: T_query_match
 * with its own (both in MRPT's convention, as VerificationResult holds
 * them). */
TwoWayAgreement compareTwoWays(const Eigen::Isometry3d& forward, const mrpt::math::CMatrixDouble66& forward_information,
							   const Eigen::Isometry3d& back, const mrpt::math::CMatrixDouble66& back_information);

}  // namespace placerec
