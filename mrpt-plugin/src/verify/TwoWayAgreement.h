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
 * the match's), so their gap measures how far the depths pull the pose.
 * A fixed tolerance in metres ignores how well each way is determined: a
 * loop whose ways are 0.7 m apart along a direction both leave loose (far
 * points along the road) is as sure as one 0.3 m apart, and a gap of 0.3 m
 * across a direction both pin to centimetres is not. */
struct TwoWayAgreement
{
	/** The gap T_match_query * T_query_match, which is the identity when
	 * the two ways agree. */
	double apart_m = 0, apart_deg = 0;
	/** e^T S^-1 e of that gap (MRPT's right-perturbation convention,
	 * translation then rotation vector), S the two ways' covariances
	 * summed: chi-square with 6 degrees of freedom if the ways' errors
	 * were independent and their informations honest. */
	double squared_mahalanobis = 0;
	/** The information-weighted mean of the two ways, as T_match_query,
	 * and its information in MRPT's convention: the two ways share their
	 * matches, so the mean is credited the mean of their informations (not
	 * their sum), and the gap's half is added to its covariance along the
	 * gap, where the two ways say the pose is that uncertain. */
	Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
	mrpt::math::CMatrixDouble66 mean_information;
};

/** `forward`: T_match_query with its information; `back`: T_query_match
 * with its own (both in MRPT's convention, as VerificationResult holds
 * them). */
TwoWayAgreement compareTwoWays(const Eigen::Isometry3d& forward, const mrpt::math::CMatrixDouble66& forward_information,
							   const Eigen::Isometry3d& back, const mrpt::math::CMatrixDouble66& back_information);

}  // namespace placerec
