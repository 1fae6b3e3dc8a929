/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/InputError.h>
#include <placerec/io/KittiFiles.h>

#include <filesystem>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

TEST(KittiFiles, RealScansHaveTheirPointCounts)
{
	const std::vector<std::pair<std::string, size_t>> scans = {
		{"000094", 121618}, {"000095", 121671}, {"000198", 123034}, {"000199", 122914}};
	for (const auto& [name, count] : scans)
	{
		const LidarCloud c = readKittiBin(dataPath("kitti00/velodyne/" + name + ".bin"));
		EXPECT_EQ(c.size(), count) << name;
		ASSERT_TRUE(c.hasIntensity());
		float max_range = 0, max_i = 0;
		for (size_t i = 0; i < c.size(); i++)
		{
			max_range = std::max(max_range, c.points_sensor[i].norm());
			max_i = std::max(max_i, c.intensity[i]);
		}
		EXPECT_LT(max_range, 130.f);
		EXPECT_GT(max_range, 50.f);
		EXPECT_LE(max_i, 1.0f);
	}
}

TEST(KittiFiles, BinWriteReadRoundTripIsExact)
{
	const LidarCloud c = readKittiBin(dataPath("kitti00/velodyne/000094.bin"));
	TempDir dir;
	writeKittiBin(dir.file("x.bin"), c);
	EXPECT_EQ(readFile(dir.file("x.bin")), readFile(dataPath("kitti00/velodyne/000094.bin")));
}

TEST(KittiFiles, BinOfWrongSizeIsAnErrorNamingTheFile)
{
	TempDir dir;
	std::string bytes = readFile(dataPath("kitti00/velodyne/000095.bin"));
	writeFile(dir.file("cut.bin"), bytes.substr(0, 16 * 1000 + 7));
	try
	{
		readKittiBin(dir.file("cut.bin"));
		FAIL();
	}
	catch (const InputError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(dir.file("cut.bin")), std::string::npos) << msg;
		EXPECT_NE(msg.find("not a multiple of 16"), std::string::npos) << msg;
	}
	writeFile(dir.file("empty.bin"), "");
	EXPECT_THROW(readKittiBin(dir.file("empty.bin")), InputError);
	EXPECT_THROW(readKittiBin(dir.file("missing.bin")), InputError);
}

TEST(KittiFiles, CalibrationAndVelodynePosesMatchTheGroundTruth)
{
	const auto calib = readKittiCalibration(dataPath("kitti00/calib.txt"));
	EXPECT_NEAR(calib.P[2](0, 0), 718.856, 1e-9);
	EXPECT_NEAR(calib.T_cam0_velo(0, 1), -0.9999672484946, 1e-12);
	const auto poses = readKittiPoses(dataPath("kitti00/poses/00.txt"));
	const auto times = readKittiTimes(dataPath("kitti00/times.txt"));
	ASSERT_EQ(poses.size(), 200u);
	ASSERT_EQ(times.size(), 200u);
	EXPECT_DOUBLE_EQ(times[198], 20.52747);
	// ground_truth.txt, frame 198: x y z = 89.758626 -52.181868 4.093101.
	const Eigen::Matrix4d T = kittiVelodynePose(poses[198], calib);
	EXPECT_NEAR(T(0, 3), 89.758626, 1e-5);
	EXPECT_NEAR(T(1, 3), -52.181868, 1e-5);
	EXPECT_NEAR(T(2, 3), 4.093101, 1e-5);
	// Frame 0 is the world origin in both frames.
	EXPECT_TRUE(kittiVelodynePose(poses[0], calib).isApprox(Eigen::Matrix4d::Identity(), 1e-9));
}

TEST(KittiFiles, MissingOrIncompleteCalibrationIsAnError)
{
	TempDir dir;
	EXPECT_THROW(readKittiCalibration(dir.file("calib.txt")), InputError);
	writeFile(dir.file("calib.txt"), "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
	try
	{
		readKittiCalibration(dir.file("calib.txt"));
		FAIL();
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find("'P1:'"), std::string::npos) << e.what();
	}
	writeFile(dir.file("calib2.txt"), "P0: 1 0 0\n");
	EXPECT_THROW(readKittiCalibration(dir.file("calib2.txt")), InputError);
}
