/* Multi-sensor place recognition (placerec). */
// Geometric verification: the closed-form fit, RANSAC under outliers, the
// gates, and the real KITTI scans through placerec-match.
#include <gtest/gtest.h>

#include <iostream>
#include <mrpt/poses/CPose3D.h>
#include <placerec/app/CommandLine.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>
#include <placerec/verify/GeometricVerifier.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>

#include "MatchApp.h"
#include "TestData.h"

using namespace placerec;

namespace
{
Eigen::Isometry3d isometry(const mrpt::math::TPose3D& p)
{
	const auto M = mrpt::poses::CPose3D(p).getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>();
	Eigen::Isometry3d T;
	for (int r = 0; r < 4; r++)
		for (int c = 0; c < 4; c++) T.matrix()(r, c) = M(r, c);
	return T;
}

/** A scene of `n` features, and the same scene seen from a vehicle moved by
 * T_match_query, with `outliers` of the match's features replaced by
 * unrelated ones. */
void makePair(const mrpt::math::TPose3D& T_match_query, size_t n, size_t outliers, double noise_m,
			  LocatedFeatures& query, LocatedFeatures& match, unsigned seed = 3)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<float> pos(-20, 20), desc(0, 1);
	std::normal_distribution<double> jitter(0, noise_m);
	const Eigen::Isometry3d T = isometry(T_match_query);
	query.descriptors.resize(Eigen::Index(n), 32);
	match.descriptors.resize(Eigen::Index(n), 32);
	query.positions.clear();
	match.positions.clear();
	for (size_t i = 0; i < n; i++)
	{
		const Eigen::Vector3f q(pos(rng), pos(rng), pos(rng) / 4);
		for (int k = 0; k < 32; k++) query.descriptors(Eigen::Index(i), k) = desc(rng);
		query.positions.push_back(q);
		Eigen::Vector3d m = T * q.cast<double>();
		match.descriptors.row(Eigen::Index(i)) = query.descriptors.row(Eigen::Index(i));
		for (int k = 0; k < 32; k++) match.descriptors(Eigen::Index(i), k) += float(jitter(rng) * 0.1);
		if (i < outliers) m = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));  // a wrong match
		match.positions.push_back((m + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng))).cast<float>());
	}
}

double angleBetween(const mrpt::math::TPose3D& a, const mrpt::math::TPose3D& b)
{
	const Eigen::Isometry3d d = isometry(a).inverse() * isometry(b);
	return Eigen::AngleAxisd(d.linear()).angle() * 180 / M_PI;
}
double distanceBetween(const mrpt::math::TPose3D& a, const mrpt::math::TPose3D& b)
{
	return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}
}  // namespace

namespace
{
/** A stereo scene: `n` points 4 to 45 m ahead of a forward camera (x
 * forward in the vehicle frame), each seen by both frames and triangulated
 * with its depth error (fx 772 px, 24 cm baseline, 0.5 px keypoints: 0.4 m
 * at 15 m, 3.6 m at 45 m), with the covariance that error has. */
void makeStereoPair(const mrpt::math::TPose3D& T_match_query, size_t n, LocatedFeatures& query, LocatedFeatures& match,
					unsigned seed = 5)
{
	std::mt19937 rng(seed);
	std::uniform_real_distribution<double> depth(4, 45), side(-0.4, 0.4), desc(0, 1);
	std::normal_distribution<double> unit(0, 1);
	const double f = 772, b = 0.24, sigma_px = 0.5;
	const Eigen::Isometry3d T = isometry(T_match_query);
	auto observe = [&](const Eigen::Vector3d& p, LocatedFeatures& out) {
		// Error along the ray (disparity) and across it (pixels).
		const double Z = p.x(), sz = Z * Z * std::sqrt(2.0) * sigma_px / (f * b), sx = Z * sigma_px / f;
		const Eigen::Vector3d ray = p.normalized();
		Eigen::Vector3d a = ray.cross(Eigen::Vector3d::UnitZ()).normalized(), c = ray.cross(a);
		out.positions.push_back((p + ray * sz * unit(rng) + (a * unit(rng) + c * unit(rng)) * sx).cast<float>());
		const Eigen::Matrix3d S = sz * sz * ray * ray.transpose() + sx * sx * (a * a.transpose() + c * c.transpose());
		out.covariances.push_back(S.cast<float>());
	};
	query.descriptors.resize(Eigen::Index(n), 32);
	match.descriptors.resize(Eigen::Index(n), 32);
	for (size_t i = 0; i < n; i++)
	{
		const double Z = depth(rng);
		const Eigen::Vector3d pq(Z, side(rng) * Z, side(rng) * Z / 4);
		for (int k = 0; k < 32; k++) query.descriptors(Eigen::Index(i), k) = float(desc(rng));
		match.descriptors.row(Eigen::Index(i)) = query.descriptors.row(Eigen::Index(i));
		observe(pq, query);
		observe(T * pq, match);
	}
}
}  // namespace

namespace
{
/** The features' pixels in a forward camera at the vehicle's origin (fx
 * 772 px, 640 x 480): what the 2D-3D verification needs. */
void addPixels(LocatedFeatures& f)
{
	PinholeCamera cam;
	cam.fx = cam.fy = 772;
	cam.cx = 320;
	cam.cy = 240;
	cam.T_vehicle_camera << 0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1;
	f.camera = cam;
	f.pixels.clear();
	for (const auto& p : f.positions)
		f.pixels.emplace_back(float(cam.fx * -p.y() / p.x() + cam.cx), float(cam.fy * -p.z() / p.x() + cam.cy));
}
}  // namespace

// Each way of a 2D-3D verification rests on one frame's stereo depths. A
// match frame whose depths are all twice the truth (its pixels right) fits
// the query at twice the true motion, exactly; the other way (the query's
// depths into the match's image) finds the true motion, so the two
// disagree by more than the caps and the loop is rejected; depths 30% long
// put the ways within the caps, and the loop keeps the pose half way.
TEST(GeometricVerifier, TwoWayProjectionRejectsAFrameWhoseDepthsAreWrong)
{
	const mrpt::math::TPose3D truth{-1.8, 0.1, 0.0, 0.01, 0.0, 0.0};
	LocatedFeatures q, m;
	makeStereoPair(truth, 80, q, m);
	addPixels(q);
	addPixels(m);
	VerificationOptions one_way;
	one_way.two_way_tolerance_m = 0;
	const VerificationOptions two_way;
	const VerificationResult good = GeometricVerifier(two_way).verify(q, m);
	EXPECT_TRUE(good.accepted) << good.reason;
	EXPECT_NE(good.reason.find("the other way"), std::string::npos) << good.reason;
	EXPECT_LT(distanceBetween(good.T_match_query, truth), 0.25);

	LocatedFeatures deep = m;
	for (auto& p : deep.positions) p *= 2.f;
	for (auto& c : deep.covariances) c *= 4.f;
	const VerificationResult fooled = GeometricVerifier(one_way).verify(q, deep);
	const VerificationResult checked = GeometricVerifier(two_way).verify(q, deep);
	std::printf("depths doubled: one way %s, %.2f m from the truth; two ways: %s\n", fooled.accepted ? "accepted" : "rejected",
				distanceBetween(fooled.T_match_query, truth), checked.reason.c_str());
	EXPECT_TRUE(fooled.accepted) << fooled.reason;
	EXPECT_GT(distanceBetween(fooled.T_match_query, truth), 1.0);
	EXPECT_FALSE(checked.accepted);

	// Depths 30% long: the ways 0.55 m apart, within the caps. Neither is
	// taken: the loop keeps the pose half way, nearer the truth than the
	// way that trusted the long depths, with the gap in its information.
	LocatedFeatures longer = m;
	for (auto& p : longer.positions) p *= 1.3f;
	for (auto& c : longer.covariances) c *= 1.69f;
	const VerificationResult long_one_way = GeometricVerifier(one_way).verify(q, longer);
	const VerificationResult halved = GeometricVerifier(two_way).verify(q, longer);
	std::printf("depths 30%% long: one way %.2f m from the truth; two ways: %s, %.2f m from the truth\n",
				distanceBetween(long_one_way.T_match_query, truth), halved.reason.c_str(),
				distanceBetween(halved.T_match_query, truth));
	ASSERT_TRUE(halved.accepted) << halved.reason;
	EXPECT_NE(halved.reason.find("half way"), std::string::npos) << halved.reason;
	EXPECT_GT(distanceBetween(long_one_way.T_match_query, truth), 0.45);
	EXPECT_LT(distanceBetween(halved.T_match_query, truth),
			  0.6 * distanceBetween(long_one_way.T_match_query, truth));
	// One sigma along the gap is at least half of it.
	const Eigen::Matrix<double, 6, 6> C = halved.information.asEigen().inverse();
	EXPECT_GT(std::sqrt(C.topLeftCorner<3, 3>().eigenvalues().real().maxCoeff()), 0.25);
}

// The 2D-3D RANSAC skips samples whose points are not as far apart in one
// frame as in the other (a wrong match among them), before P3P: most of a
// wrong candidate's samples. The right pose, among three wrong matches in
// four (each a real point of the match frame, paired with the wrong
// keypoint), is still found, with its inliers; the frame paired with
// itself shuffled is not a place.
TEST(GeometricVerifier, ProjectionRansacFindsThePoseAmongMostlyWrongMatches)
{
	const mrpt::math::TPose3D truth{-2.5, 0.4, 0.0, 0.03, 0.0, 0.0};
	LocatedFeatures q, m;
	makeStereoPair(truth, 160, q, m, 11);
	addPixels(q);
	addPixels(m);
	auto shuffled = [&](LocatedFeatures f, size_t wrong) {
		// A cyclic shift of the first `wrong` features' geometry: each
		// keeps its descriptor, so it matches the query's same index.
		std::rotate(f.positions.begin(), f.positions.begin() + 1, f.positions.begin() + long(wrong));
		std::rotate(f.covariances.begin(), f.covariances.begin() + 1, f.covariances.begin() + long(wrong));
		std::rotate(f.pixels.begin(), f.pixels.begin() + 1, f.pixels.begin() + long(wrong));
		return f;
	};
	const VerificationOptions o;
	const VerificationResult right = GeometricVerifier(o).verify(q, shuffled(m, 120));
	std::printf("40 right matches of 160: %s; %zu inliers, %.3f m, %.3f deg from the truth\n", right.reason.c_str(),
				right.inliers, distanceBetween(right.T_match_query, truth), angleBetween(right.T_match_query, truth));
	EXPECT_TRUE(right.accepted) << right.reason;
	EXPECT_GE(right.inliers, 36u);
	EXPECT_LE(right.inliers, 44u);
	EXPECT_LT(distanceBetween(right.T_match_query, truth), 0.25);
	EXPECT_LT(angleBetween(right.T_match_query, truth), 0.5);
	const VerificationResult wrong = GeometricVerifier(o).verify(q, shuffled(m, 160));
	EXPECT_FALSE(wrong.accepted) << wrong.reason;
}

// Far stereo points are off by metres along their rays: a plain distance
// test finds few inliers, the points' covariances find them and keep the
// transform right.
TEST(GeometricVerifier, StereoCovariancesAdmitFarPointsAlongTheirRays)
{
	const mrpt::math::TPose3D truth{1.2, -0.3, 0.02, 0.04, 0.0, 0.0};
	LocatedFeatures q, m;
	makeStereoPair(truth, 80, q, m);
	const VerificationOptions o;
	const VerificationResult with = GeometricVerifier(o).verify(q, m);
	LocatedFeatures qp = q, mp = m;
	qp.covariances.clear();
	mp.covariances.clear();
	const VerificationResult without = GeometricVerifier(o).verify(qp, mp);
	std::printf("stereo scene: %zu inliers with covariances, %zu without; error %.3f m %.3f deg\n", with.inliers,
				without.inliers, distanceBetween(with.T_match_query, truth), angleBetween(with.T_match_query, truth));
	EXPECT_TRUE(with.accepted) << with.reason;
	EXPECT_GT(with.inliers, 60u);
	EXPECT_EQ(with.inlier_pairs.size(), with.inliers);
	EXPECT_LT(without.inliers, with.inliers / 2);
	EXPECT_LT(distanceBetween(with.T_match_query, truth), 0.25);
	EXPECT_LT(angleBetween(with.T_match_query, truth), 0.5);
}

// ... but not across them: the same scene moved 2 m sideways in the match
// is not a place the covariances excuse.
TEST(GeometricVerifier, StereoCovariancesDoNotExcuseAWrongPlace)
{
	const mrpt::math::TPose3D truth{1.2, -0.3, 0.02, 0.04, 0.0, 0.0};
	LocatedFeatures q, m;
	makeStereoPair(truth, 80, q, m);
	// Half of the match's points shifted 2 m sideways: two rigid scenes.
	for (size_t i = 0; i < m.size(); i += 2) m.positions[i].y() += 2.0f;
	const VerificationResult r = GeometricVerifier(VerificationOptions{}).verify(q, m);
	EXPECT_LE(r.inliers, 50u) << "no transform explains both halves";
}

namespace
{
/** Descriptors as SIFT's are: whole numbers 0 - 255. */
void toByteDescriptors(LocatedFeatures& f)
{
	f.descriptors = (f.descriptors * 255.f).array().round().matrix();
}

/** `f` with its features from `first` on moved to the image-only keypoints
 * (pixel and descriptor, no point): seen in the left image, not in the
 * right one. */
LocatedFeatures withImageOnly(const LocatedFeatures& f, size_t first)
{
	LocatedFeatures out = f;
	const Eigen::Index n = f.descriptors.rows() - Eigen::Index(first);
	out.image_only_descriptors = f.descriptors.bottomRows(n).cast<uint8_t>();
	out.image_only_pixels.assign(f.pixels.begin() + long(first), f.pixels.end());
	out.descriptors.conservativeResize(Eigen::Index(first), Eigen::NoChange);
	out.positions.resize(first);
	out.covariances.resize(first);
	out.pixels.resize(first);
	return out;
}

/** A revisit whose whole-image ratio test keeps 9 right matches: 120
 * features seen by both frames, the query triangulating the first 40 only
 * (the rest image-only), and the match frame holding a copy of each of
 * features 9 - 39's descriptor elsewhere in the scene (repeated texture),
 * nearer in descriptor space than the feature itself.
 * `related`: whether the match's features beyond the first 9 are the
 * query's (a revisit) or other ones (a place sharing 9 features). */
void makeRepeatedTextureRevisit(const mrpt::math::TPose3D& truth, bool related, LocatedFeatures& q, LocatedFeatures& m)
{
	makeStereoPair(truth, 120, q, m, 17);
	toByteDescriptors(q);
	toByteDescriptors(m);
	std::mt19937 rng(23);
	std::uniform_int_distribution<int> byte(0, 255), noise(-4, 4);
	// The revisit's descriptors are the first visit's, a little changed.
	for (Eigen::Index i = 0; i < m.descriptors.rows(); i++)
		for (Eigen::Index k = 0; k < m.descriptors.cols(); k++)
			m.descriptors(i, k) = float(std::clamp(int(m.descriptors(i, k)) + noise(rng), 0, 255));
	if (!related)
		for (Eigen::Index i = 9; i < m.descriptors.rows(); i++)
			for (Eigen::Index k = 0; k < m.descriptors.cols(); k++) m.descriptors(i, k) = float(byte(rng));
	const size_t n = m.size();
	m.descriptors.conservativeResize(Eigen::Index(n + 31), Eigen::NoChange);
	for (size_t k = 9; k < 40; k++)
	{
		const size_t decoy = n + (k - 9);
		m.descriptors.row(Eigen::Index(decoy)) = q.descriptors.row(Eigen::Index(k));
		// Another feature's place, a metre aside.
		m.positions.push_back(m.positions[(k + 50) % n] + Eigen::Vector3f(0, 1, 0));
		m.covariances.push_back(m.covariances[(k + 50) % n]);
	}
	addPixels(q);
	addPixels(m);
	q = withImageOnly(q, 40);
}
}  // namespace

// Repeated texture leaves the whole-image ratio test too few matches for a
// revisit (9 < min_inliers), though they fix its pose. Guided matching at
// that pose finds the rest, the 80 image-only keypoints among them (their
// pixels are all 2D-3D needs of the query), and the loop verifies both
// ways at the true pose; without it the loop is lost.
TEST(GeometricVerifier, GuidedMatchingFindsWhatTheRatioTestLostAtTheFirstPose)
{
	const mrpt::math::TPose3D truth{-3.5, 0.3, 0.0, 0.03, 0.0, 0.0};
	LocatedFeatures q, m;
	makeRepeatedTextureRevisit(truth, true, q, m);
	ASSERT_EQ(q.size(), 40u);
	ASSERT_EQ(q.keypointCount(), 120u);
	const auto pairs = matchDescriptors(q, m, 0.9, true);
	EXPECT_EQ(std::count_if(pairs.begin(), pairs.end(), [](const auto& p) { return p.first == p.second; }), 9)
		<< "of " << pairs.size() << " ratio-test matches";
	VerificationOptions unguided;
	unguided.guided_min_inliers = 0;
	const VerificationResult lost = GeometricVerifier(unguided).verify(q, m);
	EXPECT_FALSE(lost.accepted) << lost.reason;
	const VerificationResult found = GeometricVerifier(VerificationOptions{}).verify(q, m);
	std::printf("repeated texture: without guided matching %s; with: %s, %zu inliers, %.3f m %.3f deg from the truth\n",
				lost.reason.c_str(), found.reason.c_str(), found.inliers, distanceBetween(found.T_match_query, truth),
				angleBetween(found.T_match_query, truth));
	EXPECT_TRUE(found.accepted) << found.reason;
	EXPECT_NE(found.reason.find("guided"), std::string::npos) << found.reason;
	EXPECT_EQ(lost.guided_matches, 0u);
	EXPECT_GE(found.guided_matches, 100u);
	EXPECT_NE(found.reason.find("the other way"), std::string::npos) << found.reason;
	EXPECT_GE(found.inliers, 100u);
	const size_t image_only = size_t(std::count_if(found.inlier_pairs.begin(), found.inlier_pairs.end(),
												   [&](const auto& p) { return p.first >= q.size(); }));
	EXPECT_GE(image_only, 70u) << "image-only keypoints are inliers too";
	for (const auto& [qi, mj] : found.inlier_pairs) EXPECT_EQ(qi, mj) << "every inlier is the same feature";
	EXPECT_LT(distanceBetween(found.T_match_query, truth), 0.25);
	EXPECT_LT(angleBetween(found.T_match_query, truth), 0.5);
}

// A place that shares only those 9 features with the query (its others
// unrelated) gets nothing from guided matching: no keypoint near where its
// points project looks like them, and the loop stays rejected.
TEST(GeometricVerifier, GuidedMatchingDoesNotMakeAPlaceOfNineSharedFeatures)
{
	const mrpt::math::TPose3D truth{-3.5, 0.3, 0.0, 0.03, 0.0, 0.0};
	LocatedFeatures q, m;
	makeRepeatedTextureRevisit(truth, false, q, m);
	const VerificationResult r = GeometricVerifier(VerificationOptions{}).verify(q, m);
	EXPECT_FALSE(r.accepted) << r.reason;
	EXPECT_LT(r.inliers, 12u) << r.reason;
}

TEST(GeometricVerifier, ClosedFormFitRecoversAKnownMotion)
{
	const mrpt::math::TPose3D truth{3.0, -1.5, 0.4, 0.7, -0.05, 0.03};
	LocatedFeatures q, m;
	makePair(truth, 30, 0, 0.0, q, m);
	std::vector<Eigen::Vector3d> a, b;
	for (size_t i = 0; i < q.size(); i++)
	{
		a.push_back(q.positions[i].cast<double>());
		b.push_back(m.positions[i].cast<double>());
	}
	const Eigen::Isometry3d T = fitRigidTransform(a, b);
	EXPECT_TRUE(T.isApprox(isometry(truth), 1e-5));
	EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-9);
}

TEST(GeometricVerifier, RansacFindsTheMotionAmongMostlyWrongMatches)
{
	const mrpt::math::TPose3D truth{4.0, 1.0, 0.1, 2.8, 0.02, -0.01};	// a reverse revisit
	LocatedFeatures q, m;
	makePair(truth, 200, 130, 0.03, q, m);	// 65% outliers
	const GeometricVerifier v{VerificationOptions{}};
	const VerificationResult r = v.verify(q, m);
	ASSERT_TRUE(r.accepted) << r.reason;
	EXPECT_EQ(r.reason, "accepted");
	EXPECT_NEAR(double(r.inliers), 70.0, 3.0);
	EXPECT_LT(distanceBetween(r.T_match_query, truth), 0.03);
	EXPECT_LT(angleBetween(r.T_match_query, truth), 0.2);
	EXPECT_NEAR(r.residual_m, 0.03 * std::sqrt(3.0), 0.02);
	// The information matrix is symmetric and positive definite.
	Eigen::Matrix<double, 6, 6> I;
	for (int a = 0; a < 6; a++)
		for (int b = 0; b < 6; b++) I(a, b) = r.information(a, b);
	EXPECT_TRUE(I.isApprox(I.transpose()));
	using Matrix6 = Eigen::Matrix<double, 6, 6>;
	EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6>(I).eigenvalues().minCoeff(), 0.0);
	// Reproducible for a seed.
	const VerificationResult again = v.verify(q, m);
	EXPECT_EQ(again.inliers, r.inliers);
	EXPECT_EQ(again.T_match_query.x, r.T_match_query.x);
}

TEST(GeometricVerifier, GatesRejectWhatAGroundVehicleCannotDo)
{
	const GeometricVerifier v{VerificationOptions{}};
	LocatedFeatures q, m;
	makePair({2, 0, 0, 0.1, 0, 0.5}, 100, 20, 0.02, q, m);	// rolled 29 degrees
	VerificationResult r = v.verify(q, m);
	EXPECT_FALSE(r.accepted);
	EXPECT_NE(r.reason.find("roll too large"), std::string::npos) << r.reason;
	makePair({2, 0, 0, 0.1, 0.4, 0}, 100, 20, 0.02, q, m);
	EXPECT_NE(v.verify(q, m).reason.find("pitch too large"), std::string::npos);
	makePair({40, 0, 0, 0.1, 0, 0}, 100, 20, 0.02, q, m);
	EXPECT_NE(v.verify(q, m).reason.find("translation too large"), std::string::npos);
	makePair({1, 0, 0, 0.1, 0, 0}, 100, 94, 0.02, q, m);  // 6 true matches
	r = v.verify(q, m);
	EXPECT_FALSE(r.accepted);
	// RANSAC may or may not draw three of the six: either way, no loop.
	EXPECT_TRUE(r.reason.find("too few inliers") != std::string::npos ||
				r.reason == "no consistent rigid transform")
		<< r.reason;
}

TEST(GeometricVerifier, RatioTestDropsAmbiguousMatches)
{
	LocatedFeatures q, m;
	makePair({1, 0, 0, 0, 0, 0}, 20, 0, 0.0, q, m);
	EXPECT_EQ(matchDescriptors(q, m, 0.9, true).size(), 20u);
	// Feature 0's descriptor twice in the match frame: no longer distinctive.
	m.descriptors.row(1) = m.descriptors.row(0);
	const auto pairs = matchDescriptors(q, m, 0.9, true);
	for (const auto& [i, j] : pairs) EXPECT_NE(i, 0u);
	EXPECT_EQ(pairs.size(), 18u);  // query 1 loses its own too: its best is ambiguous
}

TEST(GeometricVerifier, MatchesAreThoseOfEitherDescriptor)
{
	LocatedFeatures q, m;
	makePair({1, 0, 0, 0, 0, 0}, 20, 0, 0.0, q, m);
	// Features 0 and 1 look alike to the first descriptor; a second one
	// tells them apart, and has lost feature 5 instead.
	m.descriptors.row(1) = m.descriptors.row(0);
	q.second_descriptors = q.descriptors;
	m.second_descriptors = q.descriptors;
	m.second_descriptors.row(5).setConstant(10.f);
	LocatedFeatures q_first_only = q;
	q_first_only.second_descriptors.resize(0, 0);
	const auto first = matchDescriptors(q_first_only, m, 0.9, true);
	const auto both = matchDescriptors(q, m, 0.9, true);
	EXPECT_EQ(first.size(), 18u);
	EXPECT_TRUE(std::is_sorted(both.begin(), both.end()));
	EXPECT_EQ(both.size(), 20u) << "0 and 1 by the second descriptor, 5 by the first; no pair twice";
	for (const auto& [i, j] : both) EXPECT_EQ(i, j);
	// A second descriptor only one frame has is not compared.
	m.second_descriptors.resize(0, 0);
	EXPECT_EQ(matchDescriptors(q, m, 0.9, true).size(), 18u);
}

namespace
{
/** Runs placerec-match on two of the shared KITTI scans. */
MatchApp::StreamResult matchKitti(const std::string& query, const std::string& match)
{
	MatchApp app;
	std::ostringstream out;
	const std::string dir = test::dataPath("kitti00/velodyne/");
	EXPECT_TRUE(app.initialize({"--clouds", dir + query + ".bin", dir + match + ".bin"}, out));
	EXPECT_EQ(app.run(out), 0);
	EXPECT_EQ(app.results().size(), 1u);
	std::cout << out.str();
	return app.results().front();
}

mrpt::math::TPose3D kittiTruth(size_t query_row, size_t match_row)
{
	// Ground truth in the Velodyne frame, as import-kitti wrote it (frames
	// 94, 95, 198, 199 in that order).
	const Trajectory gt = readTumTrajectory(
		std::string(PLACEREC_BIN_DIR) + "/../share/placerec/sample/kitti00_4frames_ground_truth.txt");
	const mrpt::poses::CPose3D q(gt.poses().at(query_row).pose), m(gt.poses().at(match_row).pose);
	return (q - m).asTPose();
}
}  // namespace

TEST(MatchApp, AcceptsConsecutiveKittiScansWithTheTrueMotion)
{
	for (const auto& [a, b, ra, rb] : {std::tuple{"000094", "000095", 0, 1}, std::tuple{"000198", "000199", 2, 3}})
	{
		const auto r = matchKitti(a, b).result;
		ASSERT_TRUE(r.accepted) << a << " vs " << b << ": " << r.reason;
		const auto truth = kittiTruth(size_t(ra), size_t(rb));
		std::cout << a << " vs " << b << ": " << r.reason << ", " << r.inliers << " inliers, off the ground truth by "
				  << distanceBetween(r.T_match_query, truth) << " m, " << angleBetween(r.T_match_query, truth)
				  << " deg\n";
		EXPECT_LT(distanceBetween(r.T_match_query, truth), 0.3) << a;
		EXPECT_LT(angleBetween(r.T_match_query, truth), 1.5) << a;
		// Refined by registering the two scans, far better than asked.
		EXPECT_NE(r.reason.find("scan-refined"), std::string::npos) << r.reason;
		EXPECT_LT(distanceBetween(r.T_match_query, truth), 0.05) << a;
		EXPECT_LT(angleBetween(r.T_match_query, truth), 0.2) << a;
	}
}

TEST(MatchApp, RejectsKittiScansOfDifferentPlaces)
{
	const auto r = matchKitti("000094", "000198").result;
	EXPECT_FALSE(r.accepted) << r.inliers << " inliers";
}

// The simulated sample drive's ground truth: the true transform, each
// stream's error from it, and the video inliers' classes, drawn.
TEST(MatchApp, SaysHowALoopStandsAgainstTheGroundTruthAndDrawsItsInliers)
{
	const std::string rawlog = PLACEREC_SIM_SAMPLE_RAWLOG;
	const std::string truth = rawlog.substr(0, rawlog.rfind('/')) + "/ground_truth.txt";
	test::TempDir dir;
	MatchApp app;
	std::ostringstream out;
	ASSERT_TRUE(app.initialize(
		{"--rawlog", rawlog, "--frames", "60,24", "--truth", truth, "--draw", dir.file("inliers.png")}, out));
	ASSERT_EQ(app.run(out), 0);
	std::cout << out.str();
	const std::string said = out.str();
	EXPECT_NE(said.find("true T_match_query"), std::string::npos);
	EXPECT_NE(said.find("error from the truth"), std::string::npos);
	EXPECT_NE(said.find("inliers against the truth"), std::string::npos);
	const cv::Mat picture = cv::imread(dir.file("inliers.png"));
	ASSERT_FALSE(picture.empty());
	EXPECT_EQ(picture.cols, 640);
	EXPECT_EQ(picture.rows, 24 + 2 * 480);
	// An accepted loop of a simulated drive: most inliers are the scene
	// point they claim to be.
	const auto& video = app.results().back();
	ASSERT_EQ(video.stream, "video");
	ASSERT_TRUE(video.result.accepted) << video.result.reason;
	unsigned same = 0;
	EXPECT_EQ(std::sscanf(said.c_str() + said.find("inliers against the truth: "), "inliers against the truth: %u", &same), 1);
	EXPECT_GE(same, video.result.inliers * 2 / 3) << video.result.inliers << " inliers";
	// The lidar pair's keypoints: many repeated, and, when the pair is
	// accepted, most of its inliers pair the same point. (Its 12 true
	// matches of about 190 are a share 2,000 RANSAC samples of three find
	// only sometimes: a distance matrix summed in another order changes a
	// match or two and the pair is accepted, 13 inliers, or rejected, "no
	// consistent rigid transform"; the drive's loop detector finds the place
	// either way.) An inlier may be a neighbouring salient point within the
	// inlier distance: the same point is the truth's within 0.5 m.
	const auto& lidar = app.results().front();
	ASSERT_EQ(lidar.stream, "lidar");
	const size_t at = said.find("keypoints against the truth: ");
	ASSERT_NE(at, std::string::npos);
	unsigned repeated = 0, of = 0, nearest = 0, matched = 0, same_point = 0, matches = 0;
	ASSERT_EQ(std::sscanf(said.c_str() + at,
						  "keypoints against the truth: %u of %u repeated within 0.50 m, %u of them nearest in "
						  "descriptor, %u matched; %u of %u matches the same point",
						  &repeated, &of, &nearest, &matched, &same_point, &matches),
			  6);
	EXPECT_EQ(of, lidar.query_features);
	EXPECT_GT(repeated, of / 4);
	EXPECT_LE(nearest, repeated);
	EXPECT_LE(matched, repeated);
	EXPECT_EQ(matches, lidar.result.matches);
	EXPECT_GT(same_point, 5u);
	if (lidar.result.accepted)
	{
		EXPECT_GE(same_point, lidar.result.inliers * 2 / 3);
		// The lidar stream reports first: its error is the first one said.
		double error_m = -1, error_deg = -1;
		ASSERT_EQ(std::sscanf(said.c_str() + said.find("error from the truth: "),
							  "error from the truth: %lf m, %lf deg", &error_m, &error_deg),
				  2);
		EXPECT_LT(error_m, 0.3);
		EXPECT_LT(error_deg, 1.5);
	}

	EXPECT_THROW(app.initialize({"--clouds", "a.bin", "b.bin", "--truth", truth}, out), UsageError);
	EXPECT_THROW(app.initialize({"--rawlog", rawlog, "--frames", "60,24", "--truth", dir.file("none.txt")}, out),
				 InputError);
}

TEST(MatchApp, BadArgumentsAreUsageErrors)
{
	MatchApp app;
	std::ostringstream out;
	EXPECT_THROW(app.initialize({"--clouds", "a.bin"}, out), UsageError);
	EXPECT_THROW(app.initialize({"--rawlog", "x.rawlog", "--frames", "1"}, out), UsageError);
	EXPECT_THROW(app.initialize({"--rawlog", "x.rawlog", "--frames", "1,b"}, out), UsageError);
	ASSERT_TRUE(app.initialize({"--rawlog", PLACEREC_SAMPLE_RAWLOG, "--frames", "0,9"}, out));
	try
	{
		app.run(out);
		FAIL() << "frame 9 of a 4-frame drive accepted";
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find("has no frame 9 (it has 4 frames)"), std::string::npos) << e.what();
	}
}

TEST(VerificationOptions, EachStreamVerifiesWithItsOwnInlierGates)
{
	VerificationOptions o;
	o.min_inliers = 12;
	o.min_inliers_lidar = 6;
	o.min_inliers_lidar_unrefined = 15;
	o.min_inlier_ratio = 0.1;
	o.min_inlier_ratio_lidar = 0.05;
	const VerificationOptions video = o.forStream("video");
	EXPECT_EQ(video.min_inliers, 12);
	EXPECT_DOUBLE_EQ(video.min_inlier_ratio, 0.1);
	// The lidar stream's scans decide: fewer inliers, a lower share.
	const VerificationOptions lidar = o.forStream("lidar");
	EXPECT_EQ(lidar.min_inliers, 6);
	EXPECT_DOUBLE_EQ(lidar.min_inlier_ratio, 0.05);
	// Without scan refinement its features decide alone: the stricter gates.
	o.scan_refinement = false;
	const VerificationOptions unrefined = o.forStream("lidar");
	EXPECT_EQ(unrefined.min_inliers, 15);
	EXPECT_DOUBLE_EQ(unrefined.min_inlier_ratio, 0.1);
}
