/* Multi-sensor place recognition (placerec). */
#include "TwoWayAgreement.h"

#include <placerec/core/PoseInformation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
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

/** The inverse of a symmetric positive semi-definite matrix, its
 * eigenvalues floored relative to the largest: an information's free
 * direction becomes a very large, finite variance. */
Matrix6 flooredInverse(const Matrix6& m)
{
	const Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (m + m.transpose()));
	const double floor = std::max(1e-12, 1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff());
	const Vector6 inv = eig.eigenvalues().cwiseMax(floor).cwiseInverse();
	return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}
}  // namespace

TwoWayAgreement compareTwoWays(const Eigen::Isometry3d& forward, const mrpt::math::CMatrixDouble66& forward_information,
							   const Eigen::Isometry3d& back, const mrpt::math::CMatrixDouble66& back_information)
{
	TwoWayAgreement out;
	const Eigen::Isometry3d gap = forward * back;
	out.apart_m = gap.translation().norm();
	out.apart_deg = Eigen::AngleAxisd(gap.linear()).angle() * 180 / M_PI;

	const Matrix6 If = forward_information.asEigen(), Ib = back_information.asEigen();
	const Matrix6 Sf = flooredInverse(If), Sb = flooredInverse(Ib);
	// forward exp(ef) back exp(eb) = forward back exp(Ad_{back^-1} ef + eb).
	const Matrix6 A = adjointOf(back.inverse());
	const Matrix6 S = A * Sf * A.transpose() + Sb;
	const Vector6 e = pseudoLog(gap);
	out.squared_mahalanobis = e.dot(flooredInverse(S) * e);

	// The back way's T_match_query is back^-1 = forward exp(d): its
	// covariance there, (back exp(eb))^-1 = back^-1 exp(-Ad_back eb).
	const Vector6 d = pseudoLog(forward.inverse() * back.inverse());
	const Matrix6 B = adjointOf(back);
	const Matrix6 Ib_there = flooredInverse(B * Sb * B.transpose());
	const Vector6 half = 0.5 * d;
	out.mean = forward * pseudoExp(half);
	const Matrix6 sum = If + Ib_there;
	const Matrix6 mean_covariance = flooredInverse(0.5 * sum) + half * half.transpose();
	const Matrix6 info = flooredInverse(mean_covariance);
	out.mean_information = 0.5 * (info + info.transpose());
	return out;
}

}  // namespace placerec
