/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPose3D.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

/** The information of a relative pose, in the one convention every loop
 * edge carries: MRPT's optimiser's.
 *
 * An edge i -> j holds T_i_j, pose j seen from pose i. MRPT 2.5's
 * optimiser (mrpt::graphslam::optimize_graph_spa_levmarq, which `graph-slam
 * --3d` also runs) weights the error
 *     e = SE(3)::log((P_j ominus P_i) ominus T_i_j)
 *       = pseudo-log(T_i_j^-1 * P_i^-1 * P_j),
 * a perturbation of T_i_j on its right, i.e. expressed in frame j, ordered
 * (x, y, z, rx, ry, rz), the translation uncoupled from the rotation (MRPT's
 * pseudo-logarithm). The information is the 6x6 weight of that error. It is
 * not the (x, y, z, yaw, pitch, roll) order CPose3DPDFGaussianInf's
 * documentation names: the optimiser does not use that one.
 *
 * The verifiers and the scan registration linearise their residuals for a
 * perturbation on the other side, exp(d) * T_match_query in the match
 * frame, in (translation, rotation vector) order; mrptLoopInformation()
 * carries that over with the adjoint of the estimate. Without it, a loop
 * seen metres and tens of degrees away from its match weighs the wrong
 * directions: a corridor's free direction lands on a constrained one. */
namespace placerec
{
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/** The inverse of a symmetric positive semi-definite matrix, its
 * eigenvalues floored at `floor` first: a direction a registration leaves
 * free has almost no information, and a near-infinite covariance there. */
Matrix6 flooredInverse(const Matrix6& m, double floor);

/** Adjoint of T in (translation, rotation vector) order: to first order
 * exp(Ad_T x) * T = T * exp(x). */
Matrix6 adjointOf(const Eigen::Isometry3d& T);

/** The information of T_a_b in MRPT's convention, from the information
 * `left` of a perturbation exp(d) * T_a_b in frame a, (translation,
 * rotation vector) order. */
mrpt::math::CMatrixDouble66 mrptLoopInformation(const Matrix6& left, const Eigen::Isometry3d& T_a_b);

/** The error MRPT's optimiser weighs for an edge i -> j holding T_i_j at
 * node poses P_i and P_j (the expression of its levmarq_impl.h). */
Vector6 mrptEdgeError(const mrpt::math::TPose3D& P_i, const mrpt::math::TPose3D& P_j, const mrpt::math::TPose3D& T_i_j);

/** e^T I e of that error: the edge's term in the optimiser's objective. */
double mrptEdgeSquaredError(
	const mrpt::math::TPose3D& P_i, const mrpt::math::TPose3D& P_j, const mrpt::math::TPose3D& T_i_j,
	const mrpt::math::CMatrixDouble66& information);

/** An edge between two nodes: T_from_to and its information in MRPT's
 * convention. */
struct InformedEdge
{
	mrpt::math::TPose3D T_from_to;
	mrpt::math::CMatrixDouble66 information;
};

/** A loop moved to other nodes: the loop a -> b (T_a_b with `information`
 * in MRPT's convention) becomes the edge n -> m, T_n_a and T_m_b being the
 * frames' poses seen from their nodes (odometry). Each anchor has its own
 * covariance, in MRPT's convention for the edges n -> a and m -> b (zero for
 * an exact anchor): the edge's covariance is the loop's carried into node
 * m's frame plus both anchors', so a loop anchored through metres of
 * odometry weighs less than one measured at the nodes themselves. */
InformedEdge reanchoredLoop(
	const mrpt::math::TPose3D& T_a_b, const mrpt::math::CMatrixDouble66& information, const mrpt::math::TPose3D& T_n_a,
	const Matrix6& anchor_a_covariance, const mrpt::math::TPose3D& T_m_b, const Matrix6& anchor_b_covariance);

/** A pose fit's a-posteriori variance factor: its whitened cost (the sum
 * of r^T S^-1 r over its residuals, each with the covariance S it was
 * weighted by) per degree of freedom (`residual_components` less the 6
 * pose parameters), and never below 1. Residuals larger than their
 * covariances say make the fit's information too optimistic by this
 * factor; smaller ones do not earn more than the covariances claim. 1
 * when the fit has no spare degrees of freedom. */
double varianceFactor(double whitened_cost, size_t residual_components);

/** The diagonal covariance of odometry over `distance_m` under a noise
 * model of a constant part plus a part growing with the distance (metres,
 * degrees), in MRPT's convention. */
Matrix6 odometryCovariance(
	double distance_m, double sigma_m, double sigma_per_m, double sigma_deg, double sigma_deg_per_m);

}  // namespace placerec
