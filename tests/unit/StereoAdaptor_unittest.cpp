/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/core/format.h>
#include <mrpt/img/CImage.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <placerec/io/InputError.h>
#include <placerec/io/StereoAdaptor.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
/** A real stereo pair of mrpt-common (1024x768), in memory, with a
 * rectified calibration: 24 cm baseline like the paper's Bumblebee XB3. */
mrpt::obs::CObservationStereoImages::Ptr realPair()
{
	auto obs = mrpt::obs::CObservationStereoImages::Create();
	obs->sensorLabel = "STEREO";
	obs->imageLeft = mrpt::img::CImage(cv::imread(mrptDataset("stereo-calib/0_left.jpg")), mrpt::img::DEEP_COPY);
	obs->imageRight = mrpt::img::CImage(cv::imread(mrptDataset("stereo-calib/0_right.jpg")), mrpt::img::DEEP_COPY);
	obs->hasImageRight = true;
	for (auto* c : {&obs->leftCamera, &obs->rightCamera})
	{
		c->ncols = 1024;
		c->nrows = 768;
		c->setIntrinsicParamsFromValues(800, 800, 512, 384);
		c->dist.fill(0);
	}
	obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0.24, 0, 0, 0, 0, 0));
	return obs;
}
}  // namespace

TEST(StereoAdaptor, RectifiedPairPassesThroughWithItsCalibration)
{
	const auto obs = realPair();
	ASSERT_TRUE(isRectifiedPair(*obs));
	const StereoPair p = stereoPairFromObservation(*obs, StereoReadingOptions{}, "test");
	EXPECT_FALSE(p.rectified_here);
	EXPECT_EQ(p.left.cols, 1024);
	EXPECT_EQ(p.left.rows, 768);
	EXPECT_EQ(p.left.type(), CV_8UC1) << "converted to grey";
	EXPECT_DOUBLE_EQ(p.fx, 800);
	EXPECT_DOUBLE_EQ(p.cx, 512);
	EXPECT_NEAR(p.baseline_m, 0.24, 1e-12);
	// Pixels are the source's, in grey.
	cv::Mat grey;
	cv::cvtColor(cv::imread(mrptDataset("stereo-calib/0_left.jpg")), grey, cv::COLOR_BGR2GRAY);
	EXPECT_EQ(cv::norm(grey, p.left, cv::NORM_INF), 0.0);
}

TEST(StereoAdaptor, UnrectifiedPairIsRectifiedFromItsCalibration)
{
	auto obs = realPair();
	obs->leftCamera.dist[0] = -0.2;
	obs->rightCamera.dist[0] = -0.2;
	obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0.24, 0.002, 0, 0.01, 0.005, 0));
	ASSERT_FALSE(isRectifiedPair(*obs));
	const StereoPair p = stereoPairFromObservation(*obs, StereoReadingOptions{}, "test");
	EXPECT_TRUE(p.rectified_here);
	EXPECT_EQ(p.left.size(), p.right.size());
	EXPECT_NEAR(p.baseline_m, 0.24, 0.01) << "rectification keeps the baseline";
	EXPECT_GT(p.fx, 100);
	// The rectified image differs from the distorted source.
	cv::Mat grey;
	cv::cvtColor(cv::imread(mrptDataset("stereo-calib/0_left.jpg")), grey, cv::COLOR_BGR2GRAY);
	if (grey.size() == p.left.size()) EXPECT_GT(cv::norm(grey, p.left, cv::NORM_L1), 0.0);

	StereoReadingOptions no_rectify;
	no_rectify.rectify_unrectified = false;
	EXPECT_NE(inputErrorMessage([&] { stereoPairFromObservation(*obs, no_rectify, "drive.rawlog"); }).find("not rectified"),
			  std::string::npos);
}

TEST(StereoAdaptor, ExternallyStoredImagesLoadFromTheImagesFolder)
{
	TempDir dir;
	std::filesystem::copy_file(mrptDataset("stereo-calib/1_left.jpg"), dir.file("L.jpg"));
	std::filesystem::copy_file(mrptDataset("stereo-calib/1_right.jpg"), dir.file("R.jpg"));
	auto obs = realPair();
	mrpt::img::CImage::setImagesPathBase(dir.path());
	obs->imageLeft.setExternalStorage("L.jpg");
	obs->imageRight.setExternalStorage("R.jpg");
	const StereoPair p = stereoPairFromObservation(*obs, StereoReadingOptions{}, "drive.rawlog");
	EXPECT_EQ(p.left.cols, 1024);
	EXPECT_EQ(p.right.rows, 768);
}

TEST(StereoAdaptor, MissingUndecodableAndMismatchedImagesAreErrorsNamingTheFile)
{
	TempDir dir;
	mrpt::img::CImage::setImagesPathBase(dir.path());
	writeFile(dir.file("garbage.png"), "\x89PNG but not really an image");
	cv::imwrite(dir.file("small.png"), cv::Mat(100, 120, CV_8UC1, cv::Scalar(7)));
	std::filesystem::copy_file(mrptDataset("stereo-calib/1_left.jpg"), dir.file("L.jpg"));

	auto missing = realPair();
	missing->imageLeft.setExternalStorage("nowhere.png");
	std::string msg = inputErrorMessage([&] { stereoPairFromObservation(*missing, {}, "drive.rawlog"); });
	EXPECT_NE(msg.find(dir.file("nowhere.png")), std::string::npos) << msg;
	EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

	auto garbage = realPair();
	garbage->imageRight.setExternalStorage("garbage.png");
	msg = inputErrorMessage([&] { stereoPairFromObservation(*garbage, {}, "drive.rawlog"); });
	EXPECT_NE(msg.find(dir.file("garbage.png")), std::string::npos) << msg;
	EXPECT_NE(msg.find("does not decode"), std::string::npos) << msg;

	auto unequal = realPair();
	unequal->imageLeft.setExternalStorage("L.jpg");
	unequal->imageRight.setExternalStorage("small.png");
	msg = inputErrorMessage([&] { stereoPairFromObservation(*unequal, {}, "drive.rawlog"); });
	EXPECT_NE(msg.find("drive.rawlog"), std::string::npos) << msg;
	EXPECT_NE(msg.find("unequal size"), std::string::npos) << msg;

	// The right camera must be to the right: no depth from a zero
	// baseline, wrong depths from swapped images.
	for (const double x : {0.0, 0.0004, -0.24})
	{
		auto flat = realPair();
		flat->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(x, 0, 0, 0, 0, 0));
		msg = inputErrorMessage([&] { stereoPairFromObservation(*flat, {}, "drive.rawlog"); });
		EXPECT_NE(msg.find("drive.rawlog: stereo pair 'STEREO' has a baseline of " + mrpt::format("%g", x) + " m"),
				  std::string::npos)
			<< msg;
	}

	auto mono = realPair();
	mono->hasImageRight = false;
	EXPECT_NE(inputErrorMessage([&] { stereoPairFromObservation(*mono, {}, "drive.rawlog"); }).find("no right image"),
			  std::string::npos);
}

// MRPT deserialises a bool from its byte; a corrupt record can leave one
// holding neither 0 nor 1, which is refused rather than tested.
TEST(StereoAdaptor, ARightImageFlagThatIsNeitherZeroNorOneIsACorruptRecord)
{
	const auto obs = realPair();
	const unsigned char corrupt = 95;
	std::memcpy(&obs->hasImageRight, &corrupt, 1);
	const std::string message =
		inputErrorMessage([&] { (void)stereoPairFromObservation(*obs, StereoReadingOptions{}, "drive.rawlog"); });
	EXPECT_NE(message.find("drive.rawlog"), std::string::npos) << message;
	EXPECT_NE(message.find("hasImageRight"), std::string::npos) << message;
	EXPECT_NE(message.find("95"), std::string::npos) << message;
	const unsigned char no = 0;
	std::memcpy(&obs->hasImageRight, &no, 1);
	EXPECT_NE(inputErrorMessage([&] { (void)stereoPairFromObservation(*obs, StereoReadingOptions{}, "drive.rawlog"); })
				  .find("has no right image"),
			  std::string::npos);
}
