/* Multi-sensor place recognition (placerec). */
// The translation profile of a 2D-3D pose (src/verify/TranslationProfile.h):
// against the linearised information where depths are exact (oracle), and
// on the far-point scene whose sideways shift the linearisation misses.
#include <gtest/gtest.h>

#include <placerec/verify/GeometricVerifier.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <random>

#include "verify/TranslationProfile.h"

using namespace placerec;

namespace
{
constexpr double kFocal = 772, kBaseline = 0.24, kPixelSigma = 0.5;

/** A forward camera at the vehicle's origin: z forward, x right, y down. */
PinholeCamera forwardCamera()
{
	PinholeCamera cam;
	cam.fx = cam.fy = kFocal;
	cam.cx = 320;
	cam.cy = 240;
	cam.T_vehicle_camera << 0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1;
	cam.pixel_sigma_px = kPixelSigma;
	return cam;
}

/** Stereo depth error (one sigma) of a 24 cm rig at depth z. */
double stereoDepthSigma(double z) { return z * z * std::sqrt(2.0) * kPixelSigma / (kFocal * kBaseline); }

/** Points `near_m` to `far_m` ahead of the match camera within +-`half_angle`
 * (radians) of its axis, seen by a query camera at T_camera_match; depths
 * measured with their stereo error, pixels with `pixel_noise`. */
std::vector<RayObservation> observe(const Eigen::Isometry3d& T_camera_match, size_t n, double near_m, double far_m,
									double half_angle, double pixel_noise, bool depth_noise, unsigned seed)
{
	const PinholeCamera cam = forwardCamera();
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> depth(near_m, far_m), angle(-half_angle, half_angle);
	std::normal_distribution<double> unit(0, 1);
	std::vector<RayObservation> out;
	for (size_t i = 0; i < n; i++)
	{
		const double z = depth(rng), a = angle(rng), e = angle(rng) / 3;
		// Vehicle frame: x forward, y left, z up; the camera at the origin.
		const Eigen::Vector3d X(z, -std::tan(a) * z, -std::tan(e) * z);
		const Eigen::Vector3d c = T_camera_match * X;
		RayObservation r;
		r.origin = Eigen::Vector3d::Zero();
		r.ray = X.normalized();
		r.depth_sigma = stereoDepthSigma(X.norm());
		r.depth = X.norm() + (depth_noise ? r.depth_sigma * unit(rng) : 0.0);
		r.pixel << cam.fx * c.x() / c.z() + cam.cx + pixel_noise * unit(rng),
			cam.fy * c.y() / c.z() + cam.cy + pixel_noise * unit(rng);
		out.push_back(r);
	}
	return out;
}

/** The query camera seeing the match frame from `offset` (match vehicle
 * frame) yawed by `yaw`: camera from match vehicle frame. */
Eigen::Isometry3d cameraAt(const Eigen::Vector3d& offset, double yaw)
{
	Eigen::Isometry3d T_match_vehicle = Eigen::Isometry3d::Identity();
	T_match_vehicle.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	T_match_vehicle.translation() = offset;
	Eigen::Isometry3d T_vehicle_camera;
	T_vehicle_camera.matrix() = forwardCamera().T_vehicle_camera;
	return (T_match_vehicle * T_vehicle_camera).inverse();
}

/** The linearised information of the camera's (rotation, centre) from the
 * reprojections with the points held fixed: Gauss-Newton's J^T W J. */
Eigen::Matrix<double, 6, 6> linearisedInformation(const Eigen::Isometry3d& T_cm, const std::vector<RayObservation>& obs)
{
	const PinholeCamera cam = forwardCamera();
	Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
	for (const auto& o : obs)
	{
		const Eigen::Vector3d c = T_cm * (o.origin + o.depth * o.ray);
		Eigen::Matrix<double, 2, 3> Jp;
		Jp << cam.fx / c.z(), 0, -cam.fx * c.x() / (c.z() * c.z()), 0, cam.fy / c.z(), -cam.fy * c.y() / (c.z() * c.z());
		Eigen::Matrix3d S;
		S << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
		Eigen::Matrix<double, 2, 6> J;
		J.leftCols<3>() = -Jp * S;
		J.rightCols<3>() = -Jp * T_cm.linear();
		H += J.transpose() * J / (2 * kPixelSigma * kPixelSigma);
	}
	return H;
}
}  // namespace

// Where every depth is known (tiny priors, exact pixels) the profile is the
// quadratic form of the linearised information: a shift d along an axis
// costs d^2 / variance, the variance that axis has with the rotation and
// the other two axes free (oracle: the Schur complement of J^T W J).
TEST(TranslationProfile, WithExactDepthsItIsTheLinearisedInformation)
{
	const Eigen::Isometry3d T_cm = cameraAt({0.4, -0.3, 0.02}, 0.03);
	auto obs = observe(T_cm, 60, 4, 30, 0.35, 0.0, false, 7);
	for (auto& o : obs) o.depth_sigma = 1e-4;
	const double shift = 0.02;
	const Eigen::Matrix<double, 6, 6> covariance = linearisedInformation(T_cm, obs).inverse();
	double least = 1e300;
	for (int axis = 0; axis < 3; axis++) least = std::min(least, shift * shift / covariance(3 + axis, 3 + axis));
	const TranslationProfile p = profileTranslation(forwardCamera(), T_cm, obs, kPixelSigma, shift);
	std::printf("exact depths: profile %.3f, linearised %.3f (axis %d)\n", p.least_increase, least, p.axis);
	EXPECT_NEAR(p.least_increase, least, 0.03 * least);
}

// Far points along similar rays (a street's end 40 - 55 m ahead, +-15
// degrees): the linearisation says the sideways position is known to a
// decimetre, but depths within their stereo error and a yaw explain a
// metre's shift: the profile says so. Near points (5 - 15 m) rule it out.
TEST(TranslationProfile, FarPointsDoNotPinASidewaysShiftNearPointsDo)
{
	const Eigen::Isometry3d truth = cameraAt({0.3, 2.0, 0.0}, -0.037);
	const auto far = observe(truth, 40, 40, 55, 0.26, kPixelSigma, true, 11);
	const Eigen::Matrix<double, 6, 6> covariance = linearisedInformation(truth, far).inverse();
	const double lateral_sigma = std::sqrt(covariance(4, 4));  // the centre's y
	const TranslationProfile p = profileTranslation(forwardCamera(), truth, far, kPixelSigma, 1.0);
	std::printf("far points: linearised sideways sigma %.3f m; a 1 m shift along %c%c costs %.2f\n", lateral_sigma,
				p.sign > 0 ? '+' : '-', "xyz"[p.axis], p.least_increase);
	EXPECT_LT(lateral_sigma, 0.2) << "the linearisation claims the shift is determined";
	EXPECT_LT(p.least_increase, 10.83);
	EXPECT_NE(p.axis, 2) << "the weak direction is along the ground";

	auto mixed = far;
	const auto near = observe(truth, 15, 5, 15, 0.5, kPixelSigma, true, 12);
	mixed.insert(mixed.end(), near.begin(), near.end());
	const TranslationProfile q = profileTranslation(forwardCamera(), truth, mixed, kPixelSigma, 1.0);
	std::printf("with 15 near points: a 1 m shift costs at least %.1f\n", q.least_increase);
	EXPECT_GT(q.least_increase, 100.0);
}

namespace
{
/** Stereo features of points seen from the match vehicle (origin) and from
 * a query vehicle at T_match_query, with their stereo covariances and
 * pixels: the located features verification gets. */
void stereoPair(const Eigen::Isometry3d& T_match_query, const std::vector<Eigen::Vector3d>& points, LocatedFeatures& query,
				LocatedFeatures& match, unsigned seed)
{
	const PinholeCamera cam = forwardCamera();
	std::mt19937 rng(seed);
	std::normal_distribution<double> unit(0, 1);
	std::uniform_real_distribution<float> desc(0, 1);
	auto add = [&](const Eigen::Vector3d& p, LocatedFeatures& out) {
		const double sz = stereoDepthSigma(p.x()), sx = p.x() * kPixelSigma / kFocal;
		const Eigen::Vector3d ray = p.normalized();
		const Eigen::Vector3d a = ray.cross(Eigen::Vector3d::UnitZ()).normalized(), c = ray.cross(a);
		out.positions.push_back((p + ray * sz * unit(rng)).cast<float>());
		out.covariances.push_back(
			Eigen::Matrix3d(sz * sz * ray * ray.transpose() + sx * sx * (a * a.transpose() + c * c.transpose())).cast<float>());
		out.pixels.emplace_back(float(cam.fx * -p.y() / p.x() + cam.cx + kPixelSigma * unit(rng)),
								float(cam.fy * -p.z() / p.x() + cam.cy + kPixelSigma * unit(rng)));
	};
	const Eigen::Isometry3d T_query_match = T_match_query.inverse();
	query.descriptors.resize(Eigen::Index(points.size()), 32);
	for (size_t i = 0; i < points.size(); i++)
	{
		for (int k = 0; k < 32; k++) query.descriptors(Eigen::Index(i), k) = desc(rng);
		add(points[i], match);
		add(T_query_match * points[i], query);
	}
	match.descriptors = query.descriptors;
	query.camera = match.camera = cam;
}

std::vector<Eigen::Vector3d> scenePoints(size_t n, double near_m, double far_m, unsigned seed)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> depth(near_m, far_m), side(-0.25, 0.25);
	std::vector<Eigen::Vector3d> out;
	for (size_t i = 0; i < n; i++)
	{
		const double z = depth(rng);
		out.emplace_back(z, side(rng) * z, side(rng) * z / 3);
	}
	return out;
}
}  // namespace

// Through the verifier: a revisit 2 m aside whose features are all 40 -
// 55 m away fits within a few pixels of a pose a metre or more off and is
// rejected as undetermined; the same revisit with near features (alone, or
// with the far ones) is accepted with the true transform.
TEST(TranslationProfile, TheVerifierRejectsALoopOnlyFarPointsSupport)
{
	Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
	T_match_query.linear() = Eigen::AngleAxisd(-0.037, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	T_match_query.translation() << 0.3, 2.0, 0.0;
	LocatedFeatures q, m;
	stereoPair(T_match_query, scenePoints(60, 40, 55, 3), q, m, 4);
	const VerificationOptions o;
	const VerificationResult far = GeometricVerifier(o).verify(q, m);
	std::printf("far features only: %s (x %.2f y %.2f m)\n", far.reason.c_str(), far.T_match_query.x,
				far.T_match_query.y);
	EXPECT_FALSE(far.accepted);
	EXPECT_NE(far.reason.find("translation undetermined"), std::string::npos) << far.reason;

	LocatedFeatures qn, mn;
	stereoPair(T_match_query, scenePoints(30, 5, 15, 5), qn, mn, 4);
	const VerificationResult near_only = GeometricVerifier(o).verify(qn, mn);
	EXPECT_TRUE(near_only.accepted) << near_only.reason;

	// Near and far together: the far points' pixel covariances at the true
	// pose (their depth errors seen from 2 m aside) let them support it, so
	// RANSAC does not prefer the pose at the match camera they fit exactly.
	auto points = scenePoints(60, 40, 55, 3);
	const auto near = scenePoints(30, 5, 15, 5);
	points.insert(points.end(), near.begin(), near.end());
	LocatedFeatures q2, m2;
	stereoPair(T_match_query, points, q2, m2, 4);
	const VerificationResult mixed = GeometricVerifier(o).verify(q2, m2);
	std::printf("with near features: %s (x %.2f y %.2f m)\n", mixed.reason.c_str(), mixed.T_match_query.x,
				mixed.T_match_query.y);
	EXPECT_TRUE(mixed.accepted) << mixed.reason;
	EXPECT_NEAR(mixed.T_match_query.x, 0.3, 0.25);
	EXPECT_NEAR(mixed.T_match_query.y, 2.0, 0.25);
}

// A feature whose stereo depth is wrong in one frame (a near point
// triangulated at 1.5 m in the match, 20 m in the query) still projects
// right where the two vehicles stand close; it is not an inlier, as its
// two triangulations disagree beyond their covariances.
TEST(TranslationProfile, AFeatureTheTwoFramesTriangulateApartIsNoInlier)
{
	Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
	T_match_query.translation() << 0.05, 0.0, 0.0;
	auto points = scenePoints(50, 5, 30, 8);
	LocatedFeatures q, m;
	stereoPair(T_match_query, points, q, m, 9);
	const size_t bad = 3;
	for (size_t i = 0; i < bad; i++)
	{
		m.positions[i] *= float(1.5 / m.positions[i].norm());
		m.covariances[i] = Eigen::Matrix3f::Identity() * 1e-4f;
	}
	const VerificationResult r = GeometricVerifier(VerificationOptions{}).verify(q, m);
	EXPECT_TRUE(r.accepted) << r.reason;
	for (const auto& [qi, mj] : r.inlier_pairs) EXPECT_GE(mj, bad) << "feature " << mj << " is an inlier";
	EXPECT_GE(r.inliers, 40u);
}
