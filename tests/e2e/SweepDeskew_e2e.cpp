/* Multi-sensor place recognition (placerec). */
// A simulated drive's sweeps, fired over a tenth of a second while the
// vehicle drives, read back: each frame stands for its sweep's middle (the
// ground truth's instant), and the reader takes the motion out of every
// sweep by the drive's odometry.
#include <gtest/gtest.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>

#include <cmath>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
struct ReadDrive
{
	DriveSummary summary;
	std::vector<SensorFrame> frames;
};

ReadDrive readDrive(const std::string& rawlog, bool deskew)
{
	DriveReaderOptions o;
	o.lidar.deskew = deskew;
	o.lidar.local_map_sweeps = 0;
	ReadDrive r;
	r.summary = DriveReader(rawlog, o).read([&](SensorFrame& f) { r.frames.push_back(std::move(f)); });
	return r;
}

std::string simulated(const TempDir& tmp, const std::string& name, const std::string& extra)
{
	const std::string dir = tmp.file(name);
	std::string out;
	EXPECT_EQ(runCommand(binPath("placerec-rawlog") +
	                         " simulate --profile urban --seed 29 --max-frames 5 "
	                         "--azimuth-resolution 0.5 --image-size 320x240 " +
	                         extra + " --out " + dir,
	                     out),
	          0)
	    << out;
	return dir;
}
}  // namespace

TEST(SweepDeskew, ASimulatedDrivesSweepsAreCompensatedAtTheGroundTruthsInstants)
{
	TempDir tmp;
	const std::string dir = simulated(tmp, "moving", "");
	const Trajectory truth = readTumTrajectory(dir + "/ground_truth.txt");
	const ReadDrive on = readDrive(dir + "/drive.rawlog", true),
	                off = readDrive(dir + "/drive.rawlog", false);
	ASSERT_EQ(on.frames.size(), 5u);
	ASSERT_EQ(truth.size(), 5u);
	// The scan, stamped with its first column, and the stereo pair, with
	// the sweep's middle, are one frame at the pair's instant.
	EXPECT_EQ(on.summary.frames_with_both, 5u);
	EXPECT_EQ(on.summary.sweeps_motion_compensated, 5u);
	EXPECT_EQ(on.summary.sweeps_motion_unknown, 0u);
	EXPECT_EQ(off.summary.sweeps_motion_compensated, 0u);
	for (size_t i = 0; i < 5; i++)
	{
		EXPECT_NEAR(on.frames[i].lidar->timestamp_s, truth.poses()[i].timestamp_s, 1e-6) << i;
		EXPECT_NEAR(on.frames[i].timestamp_s, truth.poses()[i].timestamp_s, 1e-6) << i;
		EXPECT_TRUE(on.frames[i].lidar->motion_compensated);
		EXPECT_FALSE(off.frames[i].lidar->motion_compensated);
		// The same points, moved by at most what the vehicle drives and
		// turns in half a sweep (8 m/s: 0.4 m, more far out in a turn).
		const auto &a = on.frames[i].lidar->points_sensor, &b = off.frames[i].lidar->points_sensor;
		ASSERT_EQ(a.size(), b.size());
		double moved = 0;
		for (size_t k = 0; k < a.size(); k++) moved = std::max(moved, double((a[k] - b[k]).norm()));
		std::printf("frame %zu: points moved up to %.3f m\n", i, moved);
		EXPECT_GT(moved, 0.3);
		EXPECT_LT(moved, 2.0);
	}
}

TEST(SweepDeskew, SweepsOfAnInstantNeedNothing)
{
	TempDir tmp;
	const std::string dir = simulated(tmp, "instant", "--sweep-duration 0 --camera off");
	const Trajectory truth = readTumTrajectory(dir + "/ground_truth.txt");
	const ReadDrive on = readDrive(dir + "/drive.rawlog", true);
	ASSERT_EQ(on.frames.size(), 5u);
	EXPECT_EQ(on.summary.sweeps_motion_compensated, 0u);
	EXPECT_EQ(on.summary.sweeps_motion_unknown, 0u);
	for (size_t i = 0; i < 5; i++)
		EXPECT_NEAR(on.frames[i].lidar->timestamp_s, truth.poses()[i].timestamp_s, 1e-6) << i;
}
