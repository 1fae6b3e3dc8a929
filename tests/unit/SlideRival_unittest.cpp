/* Multi-sensor place recognition (placerec). */
// The camera's rival along the road: a row of like bushes explains a pose
// one period along as well as the true one; a scene of unique features
// explains no slid pose.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <random>

#include "ForwardCamera.h"
#include "verify/SlideRival.h"

using namespace placerec;

namespace
{
/** Keypoints where the camera at the vehicle origin sees `points` (vehicle
 * frame), with their stereo covariance (24 cm baseline, 0.5 px). */
void observe(const std::vector<Eigen::Vector3d>& points, const Eigen::MatrixXf& descriptors, LocatedFeatures& f)
{
	const PinholeCamera cam = test::forwardCamera();
	f.camera = cam;
	f.descriptors = descriptors;
	for (const auto& p : points)
	{
		f.positions.push_back(p.cast<float>());
		f.pixels.emplace_back(float(cam.fx * -p.y() / p.x() + cam.cx), float(cam.fy * -p.z() / p.x() + cam.cy));
		const double Z = p.x(), sz = Z * Z * std::sqrt(2.0) * 0.5 / (772 * 0.24), sx = Z * 0.5 / 772;
		const Eigen::Vector3d ray = p.normalized();
		const Eigen::Vector3d a = ray.cross(Eigen::Vector3d::UnitZ()).normalized(), c = ray.cross(a);
		f.covariances.push_back(
			(sz * sz * ray * ray.transpose() + sx * sx * (a * a.transpose() + c * c.transpose())).cast<float>());
	}
}

/** Both frames of a straight road, the query `ahead_m` further along it
 * than the match. Right of the road, 4 m out, a row of bushes every
 * `period_m` (a bush: eight features at fixed spots on it); each feature of
 * a bush has the same descriptor on every bush (`alike`) or its own. Far
 * ahead, 40 features on hills, each its own. */
void makeRoad(double period_m, double ahead_m, bool alike, LocatedFeatures& query, LocatedFeatures& match)
{
	std::mt19937 rng(11);
	std::uniform_real_distribution<float> desc(0, 1);
	std::uniform_real_distribution<double> across(-30, 30), up(0, 8);
	std::vector<Eigen::Vector3d> world;
	std::vector<Eigen::VectorXf> words;
	std::vector<Eigen::VectorXf> texture(8);
	for (auto& t : texture)
	{
		t.resize(32);
		for (int k = 0; k < 32; k++) t(k) = desc(rng);
	}
	for (double x = -20; x <= 60; x += period_m)
		for (int k = 0; k < 8; k++)
		{
			world.emplace_back(x + 0.3 * (k % 4), -4.0 - 0.2 * (k / 4), 0.4 + 0.3 * (k % 3));
			Eigen::VectorXf d = texture[size_t(k)];
			if (!alike)
				for (int c = 0; c < 32; c++) d(c) = desc(rng);
			words.push_back(d);
		}
	for (int k = 0; k < 40; k++)
	{
		world.emplace_back(150 + 10 * (k % 5), across(rng), up(rng));
		Eigen::VectorXf d(32);
		for (int c = 0; c < 32; c++) d(c) = desc(rng);
		words.push_back(d);
	}
	// Each frame keeps what its camera sees ahead of it, 3 - 45 m.
	for (auto [frame, at] : {std::pair{&match, 0.0}, std::pair{&query, ahead_m}})
	{
		std::vector<Eigen::Vector3d> seen;
		std::vector<Eigen::VectorXf> seen_words;
		for (size_t i = 0; i < world.size(); i++)
		{
			const Eigen::Vector3d p = world[i] - Eigen::Vector3d(at, 0, 0);
			if (p.x() < 3 || (p.x() > 45 && world[i].x() < 100)) continue;
			seen.push_back(p);
			seen_words.push_back(words[i]);
		}
		Eigen::MatrixXf d(Eigen::Index(seen.size()), 32);
		for (size_t i = 0; i < seen.size(); i++) d.row(Eigen::Index(i)) = seen_words[i].transpose();
		observe(seen, d, *frame);
	}
}

Eigen::Isometry3d along(double x)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.translation() = Eigen::Vector3d(x, 0, 0);
	return T;
}
}  // namespace

// The features paired one bush along put the query a period off the truth
// (the case seen on a simulated rural road: 3.6 m). Guided matching at the
// true pose, one period back, pairs the bushes as well: the rival explains
// as much as the pose, and the loop cannot be told from its look-alike.
TEST(SlideRival, ARowOfLikeBushesExplainsThePoseOnePeriodAlong)
{
	const double period = 3.6, ahead = 3.6;
	LocatedFeatures q, m;
	makeRoad(period, ahead, true, q, m);
	const VerificationOptions o;
	const ImageSlideRival wrong = strongestSlideRival(q, m, along(ahead + period), o);
	std::printf("like bushes, the pose a period off: %zu guided matches at it, %zu slid %+.2f m\n", wrong.at_pose,
				wrong.at_rival, wrong.slide_m);
	// The nearest bushes, which a slide moves most, fall outside the image
	// at the wrong pose and on their look-alikes at the true one.
	EXPECT_GE(wrong.at_rival, size_t(o.image_rival_min_matches));
	EXPECT_GE(double(wrong.at_rival), (1 - o.image_rival_margin) * double(wrong.at_pose));
	EXPECT_NEAR(wrong.slide_m, -period, 0.5);
	// At the true pose too: the scene does not say which is right.
	const ImageSlideRival right = strongestSlideRival(q, m, along(ahead), o);
	std::printf("like bushes, the true pose: %zu guided matches at it, %zu slid %+.2f m\n", right.at_pose,
				right.at_rival, right.slide_m);
	EXPECT_GE(double(right.at_rival), (1 - o.image_rival_margin) * double(right.at_pose));
	EXPECT_NEAR(std::abs(right.slide_m), period, 0.5);
}

// The same road with every bush its own: no slid pose finds the pose's
// matches, however near the bushes.
TEST(SlideRival, BushesOfTheirOwnHaveNoRivalAlongTheRoad)
{
	const double period = 3.6, ahead = 3.6;
	LocatedFeatures q, m;
	makeRoad(period, ahead, false, q, m);
	const VerificationOptions o;
	const ImageSlideRival r = strongestSlideRival(q, m, along(ahead), o);
	std::printf("bushes of their own: %zu guided matches at the pose, %zu slid %+.2f m\n", r.at_pose, r.at_rival,
				r.slide_m);
	EXPECT_GE(r.at_pose, 20u);
	EXPECT_LT(double(r.at_rival), 0.2 * double(r.at_pose));
	VerificationOptions off;
	off.image_rival_search_m = 0;
	EXPECT_EQ(strongestSlideRival(q, m, along(ahead), off).slide_m, 0.0);
}
