/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/features/SiftExtractor.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>
#include <placerec/features/StereoMatcher.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "TestData.h"

using namespace placerec;
using placerec::test::mrptDataset;

namespace
{
cv::Mat realImage() { return cv::imread(mrptDataset("stereo-calib/0_left.jpg"), cv::IMREAD_GRAYSCALE); }

/** A rendered scene with exact depth: the real image as a textured plane
 * `depth` metres in front of a rectified pair (fx 800 px, 24 cm baseline)
 * looking forward on the vehicle (z_cam = x_vehicle), 1.5 m up. */
StereoPair planeAt(double depth)
{
	const cv::Mat left = realImage();
	const double fx = 800, baseline = 0.24, disparity = fx * baseline / depth;
	cv::Mat right;
	const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -disparity, 0, 1, 0);
	cv::warpAffine(left, right, shift, left.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
	StereoPair pair;
	pair.left = left;
	pair.right = right;
	pair.fx = pair.fy = fx;
	pair.cx = left.cols / 2.0;
	pair.cy = left.rows / 2.0;
	pair.baseline_m = baseline;
	pair.left_camera_pose_on_vehicle = mrpt::math::TPose3D(0, 0, 1.5, -M_PI / 2, 0, -M_PI / 2);
	return pair;
}
}  // namespace

TEST(SiftExtractor, SmallestScalesAreDroppedAndTheCapKeepsTheStrongest)
{
	SiftOptions all;
	all.min_size_px = 0;
	all.max_features = 100000;
	const SiftFeatures every = SiftExtractor(all).extract(realImage());
	ASSERT_GT(every.size(), 200u);
	EXPECT_EQ(every.descriptors.rows(), Eigen::Index(every.size()));
	EXPECT_EQ(every.descriptors.cols(), 128);

	SiftOptions big = all;
	big.min_size_px = 8;
	const SiftFeatures kept = SiftExtractor(big).extract(realImage());
	const size_t expected = size_t(std::count_if(every.keypoints.begin(), every.keypoints.end(),
												 [](const cv::KeyPoint& k) { return k.size >= 8.f; }));
	EXPECT_EQ(kept.size(), expected) << "exactly the features of 8 px and more remain";
	for (const auto& k : kept.keypoints) EXPECT_GE(k.size, 8.f);
	EXPECT_LT(kept.size(), every.size());

	SiftOptions capped = all;
	capped.max_features = 50;
	const SiftFeatures top = SiftExtractor(capped).extract(realImage());
	ASSERT_EQ(top.size(), 50u);
	std::vector<float> responses;
	for (const auto& k : every.keypoints) responses.push_back(k.response);
	std::sort(responses.rbegin(), responses.rend());
	EXPECT_GE(top.keypoints.back().response, responses[60]) << "the strongest are kept";
}

// Skipping OpenCV's double-size octave (SIFT on the halved image, keypoints
// mapped back) must find the full-resolution detector's features of the
// sizes kept, at the same pixels: stereo triangulation relies on it.
TEST(SiftExtractor, HalvedImageKeypointsLieWhereFullResolutionSiftFindsThem)
{
	SiftOptions full;
	full.skip_double_size_octave = false;
	full.min_size_px = 8;
	full.max_features = 100000;
	SiftOptions halved = full;
	halved.skip_double_size_octave = true;
	const SiftFeatures a = SiftExtractor(full).extract(realImage());
	const SiftFeatures b = SiftExtractor(halved).extract(realImage());
	ASSERT_GT(b.size(), 100u);
	size_t found = 0;
	for (const auto& k : b.keypoints)
		for (const auto& r : a.keypoints)
			if (cv::norm(k.pt - r.pt) < 0.5 && std::abs(k.size - r.size) < 0.15f * r.size)
			{
				found++;
				break;
			}
	std::printf("halved image: %zu features of 8 px and more, %zu of them within 0.5 px of full-resolution ones (of %zu)\n",
				b.size(), found, a.size());
	EXPECT_GT(double(found), 0.7 * double(b.size()));
	EXPECT_GT(double(b.size()), 0.7 * double(a.size())) << "about as many features";
}

TEST(SiftExtractor, BadImagesAreErrors)
{
	const SiftExtractor x{SiftOptions{}};
	EXPECT_THROW(x.extract(cv::Mat()), std::invalid_argument);
	EXPECT_THROW(x.extract(cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.5))), std::invalid_argument);
	EXPECT_EQ(x.extract(cv::Mat(100, 100, CV_8UC1, cv::Scalar(7))).size(), 0u) << "a flat image has no features";
}

// A rendered scene with exact depth: a textured plane 10 m in front of a
// rectified pair (fx 800 px, 24 cm baseline: disparity 19.2 px).
TEST(StereoMatcher, TriangulatedDepthOfAPlaneAtTenMetres)
{
	const double depth = 10.0;
	const StereoPair pair = planeAt(depth);
	const cv::Mat &left = pair.left, &right = pair.right;

	const SiftOptions o;
	const SiftExtractor x(o);
	const auto lf = x.extract(left), rf = x.extract(right);
	const auto points = matchStereo(pair, lf, rf, o);
	ASSERT_GT(points.size(), lf.size() / 3) << "most features match";
	std::vector<double> err;
	for (const auto& p : points)
	{
		err.push_back(std::abs(p.point_camera.z() - depth) / depth);
		EXPECT_NEAR(p.point_vehicle.x(), p.point_camera.z(), 1e-3) << "forward axis";
		EXPECT_NEAR(p.point_vehicle.z(), 1.5 - p.point_camera.y(), 1e-3) << "up axis";
	}
	std::sort(err.begin(), err.end());
	std::printf("stereo: %zu of %zu features triangulated, median depth error %.3f%%\n", points.size(), lf.size(),
				100 * err[err.size() / 2]);
	EXPECT_LT(err[err.size() / 2], 0.02) << "median relative depth error";
}

// A textured plane 60 m ahead (disparity 3.2 px, depth sigma 13 m):
// its features fix directions, which the 2D-3D verification weighs by
// their covariance, so they verify at the default max_depth_sigma_m (30
// m) and, but for stereo mismatches, not at 10 m. The words use every
// feature either way.
TEST(StereoMatcher, FarFeaturesVerifyUpToTheDepthSigmaGate)
{
	SensorFrame frame;
	frame.stereo = planeAt(60.0);

	const SiftOptions by_default;
	SiftOptions near_only;
	near_only.max_depth_sigma_m = 10.0;
	const auto kept = makeStreamFeatures("video", VdLsdOptions{}, by_default)->extract(frame);
	const auto dropped = makeStreamFeatures("video", VdLsdOptions{}, near_only)->extract(frame);
	ASSERT_TRUE(kept && dropped);
	std::printf("plane at 60 m: %zu of %ld features verify at 30 m depth sigma, %zu at 10 m\n", kept->located.size(),
				long(kept->descriptors.rows()), dropped->located.size());
	EXPECT_GT(kept->located.size(), size_t(kept->descriptors.rows()) / 3);
	// Those left at 10 m are mismatches the stereo put nearer than 51 m.
	EXPECT_LT(dropped->located.size(), kept->located.size() / 5);
	for (const auto& p : dropped->located.positions) EXPECT_LT(p.x(), 52.f);
	EXPECT_EQ(kept->descriptors.rows(), dropped->descriptors.rows());
	for (const auto& c : kept->located.covariances) EXPECT_LE(std::sqrt(c.trace()), 30.0f);
}

TEST(StereoMatcher, NoMatchesWithoutFeaturesOrCalibration)
{
	StereoPair pair;
	EXPECT_TRUE(matchStereo(pair, SiftFeatures{}, SiftFeatures{}, SiftOptions{}).empty());
}
