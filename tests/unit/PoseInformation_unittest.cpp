/* Multi-sensor place recognition (placerec). */
// Loop information in MRPT's convention, checked against MRPT itself: for
// node poses near a loop's estimate, the term MRPT's optimiser adds for the
// edge (its own error function, weighted by the information the verifier
// or the registration derived) must equal the change of the measurement's
// own cost (the residuals the information was linearised from). Checked on
// a corridor's point-to-plane registration and on a far-point stereo loop,
// where the information is strongly anisotropic and the loop's pose is
// metres and tens of degrees from its match: exactly where information in
// the match frame, reordered only, weighs the wrong directions.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/Lie/SE.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/core/SplitMix64.h>
#include <placerec/slam/PoseGraph.h>
#include <placerec/verify/GeometricVerifier.h>
#include <placerec/verify/ScanRegistration.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <functional>
#include <iostream>
#include <random>

using namespace placerec;
using mrpt::math::TPose3D;
using mrpt::poses::CPose3D;

namespace
{
CPose3D exp6(const Vector6& x)
{
	mrpt::math::CVectorFixedDouble<6> v;
	for (int k = 0; k < 6; k++) v[k] = x(k);
	return mrpt::poses::Lie::SE<3>::exp(v);
}

/** The information in the match frame reordered to (x, y, z, yaw, pitch,
 * roll), without the adjoint: the convention the loops had before. */
mrpt::math::CMatrixDouble66 matchFrameReordered(const mrpt::math::CMatrixDouble66& mrpt_info, const TPose3D& T)
{
	const Matrix6 inv_ad = adjointOf(toIsometry(T)).inverse();
	const Matrix6 left = inv_ad.transpose() * mrpt_info.asEigen() * inv_ad;
	const int order[6] = {0, 1, 2, 5, 4, 3};
	mrpt::math::CMatrixDouble66 out;
	for (int r = 0; r < 6; r++)
		for (int c = 0; c < 6; c++) out(r, c) = left(order[r], order[c]);
	return out;
}

/** The worst relative disagreement, over random perturbations of both
 * nodes (world frame, `step_m` and `step_rad`), between MRPT's edge term
 * for the loop (T_hat, info) and `cost` of the relative pose the nodes
 * imply (cost(T_hat) = 0). */
double worstDisagreement(
	const std::function<double(const Eigen::Isometry3d&)>& cost, const TPose3D& T_hat,
	const mrpt::math::CMatrixDouble66& info, double step_m, double step_rad)
{
	const CPose3D W(12.0, -4.0, 0.3, 1.1, 0.02, -0.01);  // the match node, anywhere in the world
	std::mt19937 rng(7);
	std::normal_distribution<double> unit(0, 1);
	auto perturbation = [&] {
		Vector6 x;
		for (int k = 0; k < 6; k++) x(k) = unit(rng) * (k < 3 ? step_m : step_rad);
		return exp6(x);
	};
	double worst = 0;
	for (int s = 0; s < 60; s++)
	{
		const CPose3D P_i = perturbation() + W;
		const CPose3D P_j = perturbation() + (W + CPose3D(T_hat));
		const double f = cost(toIsometry((P_j - P_i).asTPose()));
		const double g = mrptEdgeSquaredError(P_i.asTPose(), P_j.asTPose(), T_hat, info);
		worst = std::max(worst, std::abs(f - g) / std::max(f + g, 1e-12));
	}
	return worst;
}

/** A corridor 60 m long and 6 m wide along the match frame's x: a floor
 * and two walls, points exactly on them every `spacing` m from `offset`,
 * the walls' feet 0.8 m above the floor (no corner whose points mix two
 * planes' normals). Each point carries its plane (normal n, n . p = d). */
struct PlanePoint
{
	Eigen::Vector3d p, n;
	double d;
};
std::vector<PlanePoint> corridor(double spacing, double offset)
{
	std::vector<PlanePoint> out;
	for (double x = -30 + offset; x <= 30; x += spacing)
	{
		for (double y = -2.5 + offset; y <= 2.5; y += spacing)
			out.push_back({{x, y, -1.8}, Eigen::Vector3d::UnitZ(), -1.8});
		for (double z = -1.0 + offset; z <= 2; z += spacing)
		{
			out.push_back({{x, 3, z}, Eigen::Vector3d::UnitY(), 3});
			out.push_back({{x, -3, z}, Eigen::Vector3d::UnitY(), -3});
		}
	}
	return out;
}
}  // namespace

TEST(PoseInformation, TheAdjointMovesAPerturbationAcrossThePose)
{
	const CPose3D T(4.0, -2.0, 0.5, 0.7, -0.1, 0.2);
	Vector6 x;
	x << 1e-5, -2e-5, 3e-5, 2e-5, -1e-5, 3e-5;
	const CPose3D right = T + exp6(x), left = exp6(adjointOf(toIsometry(T.asTPose())) * x) + T;
	EXPECT_LT((right.asVectorVal() - left.asVectorVal()).norm(), 1e-8) << "second order in x only";
}

TEST(PoseInformation, MrptsOptimiserWeighsACorridorRegistrationAsItsResidualsDo)
{
	const TPose3D truth{4.0, 1.0, 0.05, 0.5, 0.01, 0.0};  // 29 degrees of yaw between the frames
	const Eigen::Isometry3d T_truth = toIsometry(truth);
	std::vector<Eigen::Vector3f> match, query;
	for (const auto& pp : corridor(0.25, 0)) match.push_back(pp.p.cast<float>());
	const std::vector<PlanePoint> seen = corridor(0.25, 0.11);
	for (const auto& pp : seen) query.push_back((T_truth.inverse() * pp.p).cast<float>());
	const ScanRegistrationResult reg = registerScans(query, match, toIsometry({4.3, 0.8, 0.0, 0.47, 0.0, 0.0}));
	ASSERT_TRUE(reg.converged);
	const TPose3D T_hat = toTPose(reg.T_match_query);
	const double sigma = 0.02;
	const mrpt::math::CMatrixDouble66 info = mrptLoopInformation(reg.hessian / (sigma * sigma), reg.T_match_query);

	// The measurement's own cost: the query points' distances to the planes
	// they lie on.
	auto cost = [&](const Eigen::Isometry3d& T) {
		double sum = 0;
		for (size_t k = 0; k < seen.size(); k++)
		{
			const double r = seen[k].n.dot(T * query[k].cast<double>()) - seen[k].d;
			sum += r * r;
		}
		return sum / (sigma * sigma);
	};
	ASSERT_LT(cost(reg.T_match_query), 1e-3) << "the registration ends on the planes";
	EXPECT_LT(worstDisagreement(cost, T_hat, info, 0.01, 0.001), 0.1);
	EXPECT_GT(worstDisagreement(cost, T_hat, matchFrameReordered(info, T_hat), 0.01, 0.001), 0.5)
		<< "the match frame's information, reordered only, weighs the wrong directions";

	// The corridor's free direction shows as the least information, along
	// the corridor's axis seen from the query.
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> translation(info.asEigen().topLeftCorner<3, 3>());
	const Eigen::Vector3d axis_in_query = reg.T_match_query.linear().transpose() * Eigen::Vector3d::UnitX();
	EXPECT_GT(std::abs(translation.eigenvectors().col(0).dot(axis_in_query)), 0.99);
	EXPECT_LT(translation.eigenvalues()(0), 1e-3 * translation.eigenvalues()(2));
}

TEST(PoseInformation, MrptsOptimiserWeighsAFarPointStereoLoopAsItsResidualsDo)
{
	// Points 15 to 60 m ahead, triangulated by a 24 cm rig with 0.5 px
	// keypoints: metres along their rays, centimetres across them. Exact
	// positions (the fit lands on the truth), realistic covariances.
	const TPose3D truth{5.0, 1.5, 0.1, 0.35, 0.01, -0.01};
	const Eigen::Isometry3d T = toIsometry(truth);
	std::mt19937 rng(11);
	std::uniform_real_distribution<double> depth(15, 60), side(-0.4, 0.4), desc(0, 1);
	const double f = 772, b = 0.24, sigma_px = 0.5;
	auto covarianceOf = [&](const Eigen::Vector3d& p) {
		const double Z = p.x(), sz = Z * Z * std::sqrt(2.0) * sigma_px / (f * b), sx = Z * sigma_px / f;
		const Eigen::Vector3d ray = p.normalized();
		const Eigen::Vector3d a = ray.cross(Eigen::Vector3d::UnitZ()).normalized(), c = ray.cross(a);
		return Eigen::Matrix3d(sz * sz * ray * ray.transpose() + sx * sx * (a * a.transpose() + c * c.transpose()));
	};
	LocatedFeatures q, m;
	const size_t n = 60;
	q.descriptors.resize(Eigen::Index(n), 32);
	m.descriptors.resize(Eigen::Index(n), 32);
	for (size_t i = 0; i < n; i++)
	{
		const double Z = depth(rng);
		const Eigen::Vector3d pq(Z, side(rng) * Z, side(rng) * Z / 4), pm = T * pq;
		for (int k = 0; k < 32; k++) q.descriptors(Eigen::Index(i), k) = float(desc(rng));
		m.descriptors.row(Eigen::Index(i)) = q.descriptors.row(Eigen::Index(i));
		q.positions.push_back(pq.cast<float>());
		m.positions.push_back(pm.cast<float>());
		q.covariances.push_back(covarianceOf(pq).cast<float>());
		m.covariances.push_back(covarianceOf(pm).cast<float>());
	}
	VerificationOptions o;
	o.stereo_verification = StereoVerification::Points;
	const VerificationResult r = GeometricVerifier(o).verify(q, m);
	ASSERT_EQ(r.inliers, n) << r.reason;

	// The measurement's own cost: each pair's residual against the two
	// points' covariances and the verifier's floor.
	const double floor_variance = o.inlier_threshold_m * o.inlier_threshold_m / 11.345;
	const Eigen::Isometry3d T_hat = toIsometry(r.T_match_query);
	std::vector<Eigen::Matrix3d> weights;
	for (size_t i = 0; i < n; i++)
		weights.push_back((T_hat.linear() * q.covariances[i].cast<double>() * T_hat.linear().transpose() +
						   m.covariances[i].cast<double>() + floor_variance * Eigen::Matrix3d::Identity())
							  .inverse());
	auto cost = [&](const Eigen::Isometry3d& X) {
		double sum = 0;
		for (size_t i = 0; i < n; i++)
		{
			const Eigen::Vector3d d = X * q.positions[i].cast<double>() - m.positions[i].cast<double>();
			sum += d.dot(weights[i] * d);
		}
		return sum;
	};
	ASSERT_LT(cost(T_hat), 1e-6);
	EXPECT_LT(worstDisagreement(cost, r.T_match_query, r.information, 0.01, 0.0005), 0.05);
	EXPECT_GT(worstDisagreement(cost, r.T_match_query, matchFrameReordered(r.information, r.T_match_query), 0.01, 0.0005),
			  0.5)
		<< "the match frame's information, reordered only, weighs the wrong directions";
}

// The convention claimed is the one MRPT's optimiser uses: two loops
// between a fixed node and a free one, each certain where the other is
// not, meet at their information-weighted mean in MRPT's error coordinates
// (rotations ordered rx, ry, rz about the free node's own axes).
TEST(PoseInformation, MrptsOptimiserMeetsTwoLoopsAtTheirInformationWeightedMean)
{
	PoseGraphOptions options;
	options.loop_min_sigma_m = 1e-3;  // caps far above these loops' information
	options.loop_min_sigma_deg = 1e-3;
	PoseGraph g(options);
	const TPose3D T_a{6.0, 2.0, 0.3, 0.8, 0.05, -0.02};
	Vector6 d;
	d << 0.004, -0.006, 0.002, 0.0004, -0.0006, 0.0008;  // millimetres and a twentieth of a degree apart
	const TPose3D T_b = (CPose3D(T_a) + exp6(d)).asTPose();
	Vector6 ia, ib;
	ia << 1e4, 10, 1e3, 1e5, 100, 10;	// a certain in x and rx
	ib << 10, 1e4, 100, 10, 1e3, 1e5;	// b in y and rz
	mrpt::math::CMatrixDouble66 Ia, Ib;
	Ia = Matrix6(ia.asDiagonal());
	Ib = Matrix6(ib.asDiagonal());
	g.addNode(0, 0.0, {0, 0, 0, 0, 0, 0});
	g.addNode(1, 1.0, T_a);
	g.addLoopEdge(0, 1, T_a, Ia);
	g.addLoopEdge(0, 1, T_b, Ib);
	const PoseGraphOptimisation run = g.optimise();
	std::cout << run.iterations << " iterations, " << run.initial_squared_error << " -> " << run.final_squared_error << "\n";
	// The minimum of e^T Ia e + (e - d)^T Ib (e - d), e the free node's
	// right perturbation of T_a.
	const Vector6 e = (ia + ib).cwiseInverse().cwiseProduct(ib.cwiseProduct(d));
	const TPose3D expected = (CPose3D(T_a) + exp6(e)).asTPose();
	const TPose3D got = g.trajectory().poses().back().pose;
	const Vector6 diff = mrptEdgeError({0, 0, 0, 0, 0, 0}, got, expected);
	auto objective = [&](const TPose3D& p) {
		return mrptEdgeSquaredError({0, 0, 0, 0, 0, 0}, p, T_a, Ia) + mrptEdgeSquaredError({0, 0, 0, 0, 0, 0}, p, T_b, Ib);
	};
	std::cout << "objective at the optimiser's pose " << objective(got) << ", at the expected " << objective(expected)
			  << ", at T_a " << objective(T_a) << "\n";
	// Within 5% of the loops' disagreement (the rest is the linearisation
	// and the optimiser's stopping rule); rotations ordered (yaw, pitch,
	// roll) instead would put it at the other loop in rx.
	EXPECT_LT(diff.head<3>().norm(), 0.05 * d.head<3>().norm()) << diff.transpose();
	EXPECT_LT(diff.tail<3>().norm(), 0.05 * d.tail<3>().norm()) << diff.transpose();
	// The graph's squared error is the optimiser's own objective.
	EXPECT_NEAR(g.squaredError(),
				mrptEdgeSquaredError({0, 0, 0, 0, 0, 0}, got, T_a, Ia) +
					mrptEdgeSquaredError({0, 0, 0, 0, 0, 0}, got, T_b, Ib),
				1e-9);
}

// A loop measured between two frames and moved to the nodes the frames
// hang from: with exact anchors the edge weighs node poses exactly as the
// loop weighed the frames' poses; uncertain anchors only lower it.
TEST(PoseInformation, AReanchoredLoopWeighsTheNodesAsTheLoopWeighedTheFrames)
{
	const TPose3D T_a_b{5.0, -1.0, 0.1, 0.6, 0.02, 0.0}, T_n_a{1.5, 0.2, 0.0, 0.05, 0.0, 0.0},
		T_m_b{-2.0, 0.4, 0.0, -0.1, 0.0, 0.0};
	Vector6 diag;
	diag << 1e4, 10, 1e3, 1e5, 100, 1e4;
	mrpt::math::CMatrixDouble66 info;
	info = Matrix6(diag.asDiagonal());
	const InformedEdge exact = reanchoredLoop(T_a_b, info, T_n_a, Matrix6::Zero(), T_m_b, Matrix6::Zero());
	std::mt19937 rng(3);
	std::normal_distribution<double> unit(0, 1);
	const CPose3D N(3.0, 4.0, 0.0, 0.3, 0.0, 0.0);
	const CPose3D M = N + CPose3D(exact.T_from_to);
	for (int s = 0; s < 20; s++)
	{
		Vector6 x, y;
		for (int k = 0; k < 6; k++) x(k) = unit(rng) * (k < 3 ? 0.01 : 0.001), y(k) = unit(rng) * (k < 3 ? 0.01 : 0.001);
		const CPose3D Np = exp6(x) + N, Mp = exp6(y) + M;
		const double at_nodes = mrptEdgeSquaredError(Np.asTPose(), Mp.asTPose(), exact.T_from_to, exact.information);
		const double at_frames =
			mrptEdgeSquaredError((Np + CPose3D(T_n_a)).asTPose(), (Mp + CPose3D(T_m_b)).asTPose(), T_a_b, info);
		EXPECT_NEAR(at_nodes, at_frames, 0.02 * at_frames + 1e-9);
	}
	const Matrix6 odometry = odometryCovariance(1.5, 0.02, 0.02, 0.1, 0.1);
	const InformedEdge anchored = reanchoredLoop(T_a_b, info, T_n_a, odometry, T_m_b, odometry);
	EXPECT_NEAR(CPose3D(anchored.T_from_to).distanceTo(CPose3D(exact.T_from_to)), 0.0, 1e-12);
	const Eigen::SelfAdjointEigenSolver<Matrix6> loss(exact.information.asEigen() - anchored.information.asEigen());
	EXPECT_GT(loss.eigenvalues().minCoeff(), -1e-6 * exact.information.asEigen().norm())
		<< "uncertain anchors never add information";
	EXPECT_LT(anchored.information(0, 0), exact.information(0, 0));
}

// A fit whose residuals are as large as their covariances say keeps its
// information; one whose residuals are k times larger has it divided by
// k^2; a fit better than its covariances earns nothing more, and one with
// no spare degrees of freedom is taken at its covariances.
TEST(PoseInformation, TheVarianceFactorScalesDownOnlyAFitWorseThanItsCovariances)
{
	std::mt19937 rng(5);
	std::normal_distribution<double> unit(0, 1);
	for (const double k : {1.0, 3.0})
	{
		// 200 two-component residuals k sigma off, whitened by sigma.
		double cost = 0;
		for (int i = 0; i < 400; i++) cost += std::pow(k * unit(rng), 2);
		EXPECT_NEAR(varianceFactor(cost, 400), k * k, 0.2 * k * k) << k;
	}
	EXPECT_DOUBLE_EQ(varianceFactor(10.0, 400), 1.0) << "better than the covariances";
	EXPECT_DOUBLE_EQ(varianceFactor(100.0, 6), 1.0) << "no spare degrees of freedom";
	EXPECT_DOUBLE_EQ(varianceFactor(100.0, 4), 1.0);
	EXPECT_DOUBLE_EQ(varianceFactor(40.0, 16), 4.0);
}
