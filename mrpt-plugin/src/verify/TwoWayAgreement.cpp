/* Multi-sensor place recognition (placerec). */
#include "TwoWayAgreement.h"

#include <placerec/core/PoseInformation.h>

#include <cmath>

namespace placerec
{
namespace
{
/** (translation, rotation vector) of T: MRPT's pseudo-logarithm, which is
 * the logarithm to first order about the identity. */
Vector6 pseudoLog(const Eigen::Isometry3d& T)
{
	const Eigen::AngleAxisd r(T.linear());
	Vector6 v;
	v.head<3>() = T.translation();
	v.tail<3>() = r.angle() * r.axis();
	return v;
}

Eigen::Isometry3d pseudoExp(const Vector6& v)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	const double angle = v.tail<3>().norm();
	if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, v.tail<3>() / angle).toRotationMatrix();
	T.translation() = v.head<3>();
	return T;
}
}  // namespace

TwoWayAgreement compareTwoWays(const Eigen::Isometry3d& forward, const mrpt::math::CMatrixDouble66& forward_information,
							   const Eigen::Isometry3d& back, const mrpt::math::CMatrixDouble66& back_information)
{
	TwoWayAgreement out;
	const Eigen::Isometry3d gap = forward * back;
	out.apart_m = gap.translation().norm();
	out.apart_deg = Eigen::AngleAxisd(gap.linear()).angle() * 180 / M_PI;

	// An information's free direction becomes a very large, finite variance.
	constexpr double kFloor = 1e-12;
	const Matrix6 If = forward_information.asEigen(), Ib = back_information.asEigen();
	// forward exp(ef) back exp(eb) = forward back exp(Ad_{back^-1} ef + eb).
	const Matrix6 A = adjointOf(back.inverse());
	const Matrix6 S = A * flooredInverse(If, kFloor) * A.transpose() + flooredInverse(Ib, kFloor);
	const Vector6 e = pseudoLog(gap);
	out.squared_mahalanobis = e.dot(flooredInverse(S, kFloor) * e);

	// The back way's T_match_query is back^-1 = forward exp(d), perturbed
	// as (back exp(eb))^-1 = back^-1 exp(-Ad_back eb): its information
	// there is Ad_back^-T Ib Ad_back^-1, and Ad_back^-1 = A.
	const Vector6 d = pseudoLog(forward.inverse() * back.inverse());
	const Matrix6 Ib_there = A.transpose() * Ib * A;
	const Vector6 half = 0.5 * d;
	out.mean = forward * pseudoExp(half);
	const Matrix6 mean_covariance = flooredInverse(0.5 * (If + Ib_there), kFloor) + half * half.transpose();
	const Matrix6 info = flooredInverse(mean_covariance, kFloor);
	out.mean_information = 0.5 * (info + info.transpose());
	return out;
}

}  // namespace placerec
