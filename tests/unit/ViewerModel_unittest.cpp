/* Multi-sensor place recognition (placerec). */
// What placerec-viewer draws, without a window: frame marks per filter, the
// loop list, the top view's geometry, its picture's colours where the
// frames are, and bad input.
#include <gtest/gtest.h>
#include <placerec/eval/RunFolder.h>
#include <placerec/io/InputError.h>

#include <opencv2/core.hpp>

#include <mrpt/opengl/CPointCloudColoured.h>
#include <mrpt/opengl/CSetOfLines.h>

#include "LoopInspector.h"
#include "Scene3D.h"
#include "TestData.h"
#include "ViewerModel.h"

using namespace placerec;

namespace
{
/** Six frames 20 m apart along x, odd ones 15 m north; frame 4 closes an accepted lidar loop
 * (fused) to frame 0, frame 5 a video loop verification rejected. */
void writeRun(const test::TempDir& dir, bool with_trajectory = true)
{
	std::string frames = "frame,timestamp_s,lidar_points,lidar_model,stereo_image,odom_x,odom_y,odom_z,gt_x,gt_y,gt_z\n";
	std::string tum;
	for (int f = 0; f < 6; f++)
	{
		frames += std::to_string(f) + "," + std::to_string(10.0 * f) + ",100,HDL-64E,1,,,,,,\n";
		tum += std::to_string(10.0 * f) + " " + std::to_string(20.0 * f) + " " + std::to_string(15 * (f % 2)) +
			   " 0 0 0 0 1\n";
	}
	test::writeFile(dir.file("frames.csv"), frames);
	if (with_trajectory) test::writeFile(dir.file("trajectory_optimized.txt"), tum);
	test::writeFile(dir.file("loops.csv"),
					std::string(kLoopsCsvHeader) +
						"\n"
						"4,0,40,0,lidar,0.999,30,1,accepted,1,0,0,0,0,0,1,1,refined\n"
						"4,0,40,0,fused,0.999,30,1,accepted (lidar),1,0,0,0,0,0,0,0,refined\n"
						"5,1,50,10,video,0.995,4,0,too few inliers (4 < 12),0,0,0,0,0,0,1,1,not_run\n");
	test::writeFile(dir.file("report.json"), "{\n  \"rawlog\": \"" + dir.file("gone.rawlog") + "\"\n}\n");
}

cv::Vec3b at(const cv::Mat& img, const Eigen::Vector2d& p) { return img.at<cv::Vec3b>(int(p.y() + 0.5), int(p.x() + 0.5)); }
}  // namespace

TEST(ViewerModel, MarksAndLoopsFollowTheFilter)
{
	const test::TempDir dir;
	writeRun(dir);
	const ViewerModel m = ViewerModel::load(dir.path());
	EXPECT_EQ(m.filters(), (std::vector<std::string>{"lidar", "video", "fused"}));
	const auto fused = m.marks("fused");
	EXPECT_EQ(fused[4], FrameMark::Accepted);
	EXPECT_EQ(fused[5], FrameMark::Rejected) << "a stream's rejection shows under fused";
	EXPECT_EQ(fused[0], FrameMark::NoLoop);
	EXPECT_EQ(m.marks("video")[4], FrameMark::NoLoop);
	EXPECT_EQ(m.marks("video")[5], FrameMark::Rejected);
	ASSERT_EQ(m.loops("fused").size(), 1u);
	EXPECT_EQ(m.loops("video").front()->query_frame, 5u);
	ASSERT_TRUE(m.positions()[3]);
	EXPECT_DOUBLE_EQ(m.positions()[3]->x(), 60.0) << "the optimised trajectory where there is no ground truth";
	ASSERT_EQ(m.problems().size(), 2u) << "no odometry trajectory, no rawlog";
	EXPECT_NE(m.problems()[1].find("images and clouds are unavailable"), std::string::npos) << m.problems()[1];
}

TEST(ViewerModel, TopViewFitsZoomsAboutTheCursorAndPans)
{
	const test::TempDir dir;
	writeRun(dir);
	const ViewerModel m = ViewerModel::load(dir.path());
	TopView v;
	v.fit(m.positions());
	for (const auto& p : m.positions())
	{
		const Eigen::Vector2d s = v.toScreen(*p);
		EXPECT_GE(s.x(), 0);
		EXPECT_LE(s.x(), v.width);
		EXPECT_NEAR((v.toWorld(s) - *p).norm(), 0, 1e-9);
	}
	const Eigen::Vector2d cursor(123, 456), under = v.toWorld(cursor);
	v.zoomAt(cursor, 2.5);
	EXPECT_NEAR((v.toWorld(cursor) - under).norm(), 0, 1e-9) << "the point under the cursor stays";
	const Eigen::Vector2d before = v.toScreen(*m.positions()[2]);
	v.pan(30, -10);
	EXPECT_NEAR((v.toScreen(*m.positions()[2]) - before - Eigen::Vector2d(30, -10)).norm(), 0, 1e-9);
}

TEST(ViewerModel, TheTopViewDrawsEachFrameInItsColourAndFindsTheClickedLoop)
{
	const test::TempDir dir;
	writeRun(dir);
	const ViewerModel m = ViewerModel::load(dir.path());
	TopView v;
	v.fit(m.positions());
	cv::Mat img;
	drawTopView(m, v, TopViewOptions{}, img);
	ASSERT_EQ(img.cols, v.width);
	const cv::Vec3b blue(200, 90, 30), red(30, 30, 220), green(40, 160, 40);
	EXPECT_EQ(at(img, v.toScreen(*m.positions()[3])), blue);
	EXPECT_EQ(at(img, v.toScreen(*m.positions()[4])), red);
	EXPECT_EQ(at(img, v.toScreen(*m.positions()[5])), green);
	EXPECT_EQ(loopNear(m, v, "fused", v.toScreen(*m.positions()[4]) + Eigen::Vector2d(3, 2)), std::optional<size_t>(0));
	EXPECT_FALSE(loopNear(m, v, "fused", v.toScreen(*m.positions()[3])));
}

TEST(ViewerModel, BadRunsAreClearErrorsAndAMissingRawlogIsSaid)
{
	const test::TempDir dir;
	EXPECT_THROW(ViewerModel::load(dir.path()), InputError);
	writeRun(dir, false);
	const std::string loops = test::readFile(dir.file("loops.csv"));
	test::writeFile(dir.file("loops.csv"), loops.substr(0, loops.size() - 20));
	try
	{
		ViewerModel::load(dir.path());
		FAIL() << "a truncated loops.csv loaded";
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find("loops.csv: line 4"), std::string::npos) << e.what();
	}
	test::writeFile(dir.file("loops.csv"), loops);
	const ViewerModel m = ViewerModel::load(dir.path());
	EXPECT_FALSE(m.positions()[0]) << "no trajectory at all: nothing to place the frames by";
	const LoopEvidence e = gatherLoopEvidence(*m.loops("fused")[0], m.rawlog(), "");
	EXPECT_NE(e.unavailable.find("unavailable"), std::string::npos);
	cv::Mat img;
	drawLoopInspector(e, 780, 700, img);
	EXPECT_EQ(img.rows, 700);
}

TEST(ViewerModel, TheThreeDSceneHoldsEveryFrameInItsColourAndTheAcceptedLoops)
{
	const test::TempDir dir;
	writeRun(dir);
	const ViewerModel m = ViewerModel::load(dir.path());
	TopViewOptions o;
	o.optimised = true;
	o.selected_loop = 0;
	const auto scene = buildScene3D(m, o);
	const auto frames = scene->getByClass<mrpt::opengl::CPointCloudColoured>();
	ASSERT_TRUE(frames);
	ASSERT_EQ(frames->size(), 6u);
	const auto red = frames->getPointColor(4), green = frames->getPointColor(5), blue = frames->getPointColor(3);
	EXPECT_EQ(red.R, 0xdc);
	EXPECT_EQ(green.G, 0xa0);
	EXPECT_EQ(blue.B, 0xc8);
	const auto selected = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene->getByName("selected loop"));
	ASSERT_TRUE(selected);
	EXPECT_EQ(selected->getLineCount(), 1u) << "the fused loop 4 -> 0";
	const auto track = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene->getByName("optimised"));
	ASSERT_TRUE(track);
	EXPECT_EQ(track->getLineCount(), 5u);
	EXPECT_FALSE(scene->getByName("odometry")) << "not asked for";
}
