/* Multi-sensor place recognition (placerec). */
// The two ways of a 2D-3D loop compared (src/verify/TwoWayAgreement.h):
// the gap's squared Mahalanobis distance against its closed form, the mean
// half way between the ways, and the mean's information against the gap it
// has to admit.
#include <gtest/gtest.h>

#include <placerec/core/PoseInformation.h>

#include <Eigen/Geometry>
#include <cmath>

#include "verify/TwoWayAgreement.h"

using namespace placerec;

namespace
{
/** A pose `x` metres ahead and `yaw_deg` turned. */
Eigen::Isometry3d ahead(double x, double yaw_deg = 0)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	T.translation() = Eigen::Vector3d(x, 0, 0);
	return T;
}

/** Information of independent sigmas: translation (metres) per axis, then
 * rotation (radians). */
mrpt::math::CMatrixDouble66 informationOf(const Vector6& sigmas)
{
	mrpt::math::CMatrixDouble66 I;
	I.setZero();
	for (int k = 0; k < 6; k++) I(k, k) = 1 / (sigmas[k] * sigmas[k]);
	return I;
}

Vector6 sigmasOf(double tx, double ty, double tz, double r)
{
	Vector6 s;
	s << tx, ty, tz, r, r, r;
	return s;
}
}  // namespace

// Two ways that are exact inverses: no gap, and the mean is the forward
// way with its information (the two ways' mean of equal informations).
TEST(TwoWayAgreement, InverseWaysHaveNoGapAndKeepTheirPose)
{
	const Eigen::Isometry3d forward = ahead(-3.0, 12);
	const auto I = informationOf(sigmasOf(0.1, 0.1, 0.1, 0.01));
	// The back way's covariance is the forward one's carried through the
	// inversion: Ad_forward Sigma Ad_forward^T at forward^-1.
	const Matrix6 Ad = adjointOf(forward);
	const Matrix6 Sb = Ad * I.asEigen().inverse() * Ad.transpose();
	mrpt::math::CMatrixDouble66 Ib;
	Ib = Matrix6(Sb.inverse());
	const TwoWayAgreement two = compareTwoWays(forward, I, forward.inverse(), Ib);
	EXPECT_NEAR(two.apart_m, 0, 1e-12);
	EXPECT_NEAR(two.apart_deg, 0, 1e-9);
	EXPECT_NEAR(two.squared_mahalanobis, 0, 1e-9);
	EXPECT_LT((two.mean.matrix() - forward.matrix()).norm(), 1e-9);
	EXPECT_LT((two.mean_information.asEigen() - I.asEigen()).norm() / I.asEigen().norm(), 1e-9);
}

// A pure translation gap g along x, each way sigma s per axis and rotations
// pinned: the gap's covariance is 2 s^2 along x, so e^T S^-1 e = g^2 / 2 s^2;
// the mean is half way; its variance along x is s^2 plus (g/2)^2.
TEST(TwoWayAgreement, ATranslationGapMatchesItsClosedForm)
{
	const double g = 0.7, s = 0.2;
	const auto I = informationOf(sigmasOf(s, s, s, 1e-6));
	const TwoWayAgreement two = compareTwoWays(ahead(-2.0), I, ahead(-2.0 - g).inverse(), I);
	EXPECT_NEAR(two.apart_m, g, 1e-12);
	EXPECT_NEAR(two.squared_mahalanobis, g * g / (2 * s * s), 1e-6);
	EXPECT_NEAR(two.mean.translation().x(), -2.0 - g / 2, 1e-9);
	EXPECT_NEAR(two.mean.translation().y(), 0, 1e-9);
	const Matrix6 C = two.mean_information.asEigen().inverse();
	EXPECT_NEAR(C(0, 0), s * s + g * g / 4, 1e-9);
	EXPECT_NEAR(C(1, 1), s * s, 1e-9);
}

// The mean is half way whatever the ways' informations say (they are
// overconfident, so they do not weigh it): a back way ten times surer
// leaves it in the middle, and the gap's distance is measured in the
// looser way's covariance.
TEST(TwoWayAgreement, TheMeanIsHalfWayWhateverTheInformations)
{
	const double g = 0.6;
	const auto loose = informationOf(sigmasOf(0.3, 0.3, 0.3, 1e-6));
	const auto sure = informationOf(sigmasOf(0.03, 0.03, 0.03, 1e-6));
	const TwoWayAgreement two = compareTwoWays(ahead(-4.0), loose, ahead(-4.0 - g).inverse(), sure);
	EXPECT_NEAR(two.mean.translation().x(), -4.0 - g / 2, 1e-9);
	EXPECT_NEAR(two.squared_mahalanobis, g * g / (0.09 + 0.0009), 1e-6);
	// Its variance along the gap: the mean of the informations' and half
	// the gap squared.
	const Matrix6 C = two.mean_information.asEigen().inverse();
	EXPECT_NEAR(C(0, 0), 2.0 / (1 / 0.09 + 1 / 0.0009) + g * g / 4, 1e-9);
}

// The distance does not depend on which way is called forward: swapping
// them inverts the gap (and moves it to the other frame, which changes its
// metres), whose covariance is carried along.
TEST(TwoWayAgreement, TheGapIsTheSameEitherWayRound)
{
	const Eigen::Isometry3d forward = ahead(-5.0, 20);
	Eigen::Isometry3d back = ahead(-5.4, 21.5).inverse();
	back.translation() += Eigen::Vector3d(0.1, -0.2, 0.05);
	const auto If = informationOf(sigmasOf(0.2, 0.4, 0.1, 0.02));
	const auto Ib = informationOf(sigmasOf(0.3, 0.1, 0.2, 0.01));
	const TwoWayAgreement a = compareTwoWays(forward, If, back, Ib);
	const TwoWayAgreement b = compareTwoWays(back, Ib, forward, If);
	EXPECT_GT(a.squared_mahalanobis, 1.0);
	EXPECT_NEAR(a.squared_mahalanobis, b.squared_mahalanobis, 0.05 * a.squared_mahalanobis);
	EXPECT_LT((a.mean.matrix() - b.mean.inverse().matrix()).norm(), 0.02);
}
