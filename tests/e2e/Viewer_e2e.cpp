/* Multi-sensor place recognition (placerec). */
// The real placerec-viewer window under Xvfb on a real run of a short
// simulated drive: its screenshot shows the three dot colours where the
// run's frames are and the inspector's two images; bad input is a message,
// never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "DetectApp.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
struct ViewerRun
{
	TempDir dir;
	ViewerRun()
	{
		std::string out;
		const std::string sim = binPath("placerec-rawlog") +
								" simulate --profile urban --seed 29 --length 400 --max-frames 60 --rate 0.9 --speed 10"
								" --azimuth-resolution 0.5 --image-format jpg --out " +
								dir.file("d");
		if (runCommand(sim, out) != 0) throw std::runtime_error(out);
		DetectApp app;
		std::ostringstream printed, warnings;
		app.initialize({"--rawlog", dir.file("d/drive.rawlog"), "--out", dir.file("run"), "--quiet"}, printed);
		app.run(printed, warnings);
	}
};

const ViewerRun& viewerRun()
{
	static const ViewerRun r;
	return r;
}

int viewer(const std::string& args, std::string& out)
{
	return runCommand("xvfb-run -a -s '-screen 0 1600x1000x24' " + binPath("placerec-viewer") + " " + args + " 2>&1", out);
}

size_t count(const cv::Mat& img, const cv::Rect& r, const cv::Vec3b& colour)
{
	size_t n = 0;
	for (int y = r.y; y < r.y + r.height; y++)
		for (int x = r.x; x < r.x + r.width; x++) n += img.at<cv::Vec3b>(y, x) == colour;
	return n;
}

size_t nonWhite(const cv::Mat& img, const cv::Rect& r)
{
	return size_t(r.area()) - count(img, r, cv::Vec3b(255, 255, 255));
}
}  // namespace

TEST(Viewer, ScreenshotShowsTheDotColoursAndTheLoopsTwoImages)
{
	const auto& r = viewerRun();
	std::string out;
	ASSERT_EQ(viewer(r.dir.file("run") + " --loop 0 --screenshot " + r.dir.file("shot.png"), out), 0) << out;
	const cv::Mat shot = cv::imread(r.dir.file("shot.png"));
	ASSERT_EQ(shot.cols, 700 + 780) << "the top view and the inspector side by side";
	const cv::Rect top(0, 0, 700, 700);
	EXPECT_GT(count(shot, top, cv::Vec3b(200, 90, 30)), 50u) << "blue: frames without a loop";
	EXPECT_GT(count(shot, top, cv::Vec3b(30, 30, 220)), 50u) << "red: accepted loops";
	EXPECT_GT(count(shot, top, cv::Vec3b(40, 160, 40)), 20u) << "green: loops verification rejected";
	// The inspector's two camera images fill their halves of its top band.
	const cv::Rect query_image(700 + 20, 40, 300, 200), match_image(700 + 410, 40, 300, 200);
	EXPECT_GT(nonWhite(shot, query_image), size_t(0.9 * query_image.area()));
	EXPECT_GT(nonWhite(shot, match_image), size_t(0.9 * match_image.area()));
}

// The 3-D page: MRPT's OpenGL canvas (Mesa's software GL under Xvfb) draws
// the frames' coloured points over the ground grid.
TEST(Viewer, TheThreeDViewDrawsTheFramesOnMrptsCanvas)
{
	const auto& r = viewerRun();
	std::string out;
	ASSERT_EQ(viewer(r.dir.file("run") + " --view 3d --screenshot " + r.dir.file("shot3d.png"), out), 0) << out;
	const cv::Mat shot = cv::imread(r.dir.file("shot3d.png"));
	ASSERT_GE(shot.cols, 700);
	size_t reddish = 0, bluish = 0;
	for (int y = 0; y < 700; y++)
		for (int x = 0; x < 700; x++)
		{
			const cv::Vec3b p = shot.at<cv::Vec3b>(y, x);
			reddish += p[2] > 150 && p[1] < 90 && p[0] < 90;
			bluish += p[0] > 150 && p[1] < 140 && p[2] < 90;
		}
	EXPECT_GT(reddish, 20u) << "accepted loops' frames";
	EXPECT_GT(bluish, 20u) << "frames without a loop";
}

TEST(Viewer, BadInputIsAMessageNeverACrash)
{
	const auto& r = viewerRun();
	const TempDir dir;
	std::string out;
	EXPECT_EQ(viewer(dir.path(), out), 1) << out;
	EXPECT_NE(out.find("is not an output folder of placerec-detect"), std::string::npos) << out;

	// A missing rawlog: the trajectory still shows, the inspector says why it is empty.
	ASSERT_EQ(viewer(r.dir.file("run") + " --rawlog " + dir.file("gone.rawlog") + " --loop 0 --screenshot " +
						 dir.file("shot.png"),
					 out),
			  0)
		<< out;
	EXPECT_NE(out.find("images and clouds are unavailable"), std::string::npos) << out;
	const cv::Mat shot = cv::imread(dir.file("shot.png"));
	ASSERT_FALSE(shot.empty());
	EXPECT_GT(count(shot, cv::Rect(0, 0, 700, 700), cv::Vec3b(200, 90, 30)), 50u);

	fs::copy(r.dir.file("run"), dir.file("run"));
	const std::string loops = readFile(dir.file("run/loops.csv"));
	writeFile(dir.file("run/loops.csv"), loops.substr(0, loops.size() - 25));
	EXPECT_EQ(viewer(dir.file("run"), out), 1) << out;
	EXPECT_NE(out.find("loops.csv: line"), std::string::npos) << out;
	EXPECT_EQ(viewer(r.dir.file("run") + " --filter radar", out), 2) << out;
	EXPECT_EQ(viewer(r.dir.file("run") + " --view side", out), 2) << out;
}
