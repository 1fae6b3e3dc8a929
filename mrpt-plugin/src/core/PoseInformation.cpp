/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/Lie/SE.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/core/RigidTransform.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace placerec
{
namespace
{
Eigen::Matrix3d skew(const Eigen::Vector3d& v)
{
	Eigen::Matrix3d S;
	S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
	return S;
}

Matrix6 eigenOf(const mrpt::math::CMatrixDouble66& m) { return m.asEigen(); }

mrpt::math::CMatrixDouble66 mrptOf(const Matrix6& m)
{
	mrpt::math::CMatrixDouble66 out;
	out = 0.5 * (m + m.transpose());
	return out;
}
}  // namespace

Matrix6 flooredInverse(const Matrix6& m, double floor)
{
	const Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (m + m.transpose()));
	const Vector6 inv = eig.eigenvalues().cwiseMax(floor).cwiseInverse();
	return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

Matrix6 adjointOf(const Eigen::Isometry3d& T)
{
	const Eigen::Matrix3d R = T.linear();
	Matrix6 Ad = Matrix6::Zero();
	Ad.topLeftCorner<3, 3>() = R;
	Ad.topRightCorner<3, 3>() = skew(T.translation()) * R;
	Ad.bottomRightCorner<3, 3>() = R;
	return Ad;
}

mrpt::math::CMatrixDouble66 mrptLoopInformation(const Matrix6& left, const Eigen::Isometry3d& T_a_b)
{
	// MRPT's error e = log(T^-1 * X) for the true X = exp(d) * T is
	// Ad_{T^-1} d to first order, so d = Ad_T e and d^T L d = e^T (Ad_T^T L
	// Ad_T) e.
	const Matrix6 Ad = adjointOf(T_a_b);
	return mrptOf(Ad.transpose() * left * Ad);
}

Vector6 mrptEdgeError(const mrpt::math::TPose3D& P_i, const mrpt::math::TPose3D& P_j, const mrpt::math::TPose3D& T_i_j)
{
	using mrpt::poses::CPose3D;
	const CPose3D DinvPiinvPj = (CPose3D(P_j) - CPose3D(P_i)) - CPose3D(T_i_j);
	const auto e = mrpt::poses::Lie::SE<3>::log(DinvPiinvPj);
	Vector6 out;
	for (int k = 0; k < 6; k++) out(k) = e[k];
	return out;
}

double mrptEdgeSquaredError(
	const mrpt::math::TPose3D& P_i, const mrpt::math::TPose3D& P_j, const mrpt::math::TPose3D& T_i_j,
	const mrpt::math::CMatrixDouble66& information)
{
	const Vector6 e = mrptEdgeError(P_i, P_j, T_i_j);
	return e.dot(eigenOf(information) * e);
}

InformedEdge reanchoredLoop(
	const mrpt::math::TPose3D& T_a_b, const mrpt::math::CMatrixDouble66& information, const mrpt::math::TPose3D& T_n_a,
	const Matrix6& anchor_a_covariance, const mrpt::math::TPose3D& T_m_b, const Matrix6& anchor_b_covariance)
{
	// With the truths A exp(alpha), D exp(e) and B exp(beta) (MRPT's right
	// perturbations of T_n_a, T_a_b, T_m_b), the edge's error is
	//   (A D B^-1)^-1 * A exp(alpha) D exp(e) exp(-beta) B^-1
	//   = exp(Ad_B (Ad_{D^-1} alpha + e - beta)) to first order.
	const Eigen::Isometry3d D = toIsometry(T_a_b), B = toIsometry(T_m_b);
	const Matrix6 Ad_B = adjointOf(B), Ad_Dinv = adjointOf(D.inverse());
	const Matrix6 L = eigenOf(information);
	InformedEdge out;
	using mrpt::poses::CPose3D;
	out.T_from_to = (CPose3D(T_n_a) + CPose3D(T_a_b) + (CPose3D() - CPose3D(T_m_b))).asTPose();
	if (anchor_a_covariance.isZero() && anchor_b_covariance.isZero())
	{
		// Exact anchors: e' = Ad_B e, no inversion (and none of its loss
		// along a free direction).
		const Matrix6 Ad_B_inv = adjointOf(B.inverse());
		out.information = mrptOf(Ad_B_inv.transpose() * L * Ad_B_inv);
		return out;
	}
	// Directions with less information than a kilometre's standard
	// deviation are free; floored there, their covariance stays finite.
	const Matrix6 loop_covariance = flooredInverse(L, 1e-6);
	const Matrix6 in_b =
		Ad_Dinv * anchor_a_covariance * Ad_Dinv.transpose() + loop_covariance + anchor_b_covariance;
	out.information = mrptOf(flooredInverse(Ad_B * in_b * Ad_B.transpose(), 1e-12));
	return out;
}

Matrix6 odometryCovariance(
	double distance_m, double sigma_m, double sigma_per_m, double sigma_deg, double sigma_deg_per_m)
{
	const double st = sigma_m + sigma_per_m * distance_m;
	const double sr = (sigma_deg + sigma_deg_per_m * distance_m) * M_PI / 180;
	Vector6 d;
	d << st * st, st * st, st * st, sr * sr, sr * sr, sr * sr;
	return d.asDiagonal();
}

double varianceFactor(double whitened_cost, size_t residual_components)
{
	const double dof = double(residual_components) - 6;
	return dof > 0 ? std::max(1.0, whitened_cost / dof) : 1.0;
}

}  // namespace placerec
