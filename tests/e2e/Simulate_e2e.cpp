/* Multi-sensor place recognition (placerec). */
// placerec-rawlog simulate end to end: the real executable, its files read
// back through the pipeline's own reader.
#include <gtest/gtest.h>
#include <mrpt/topography/conversions.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>

#include <filesystem>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
int simulate(const std::string& args, std::string& out)
{
	return runCommand(binPath("placerec-rawlog") + " simulate " + args, out);
}

/** A drive small enough for a test: a few frames, small images, a coarse
 * lidar. */
const std::string kSmall = "--max-frames 6 --image-size 320x240 --azimuth-resolution 1.0 ";

/** Every file under a folder, by relative path. */
std::map<std::string, std::string> filesUnder(const std::string& dir)
{
	std::map<std::string, std::string> files;
	for (const auto& e : fs::recursive_directory_iterator(dir))
		if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readFile(e.path().string());
	return files;
}
}  // namespace

TEST(SimulateTool, SameSeedGivesTheSameFilesByteForByte)
{
	TempDir tmp;
	std::string out;
	for (const char* run : {"a", "b"})
		ASSERT_EQ(simulate("--profile rural --seed 21 " + kSmall + "--out " + tmp.file(run), out), 0) << out;
	const auto a = filesUnder(tmp.file("a")), b = filesUnder(tmp.file("b"));
	ASSERT_EQ(a.size(), b.size());
	EXPECT_EQ(a.size(), 4u + 2 * 6);  // rawlog, truth, world.json, world.png, 6 stereo pairs
	for (const auto& [name, bytes] : a)
	{
		ASSERT_TRUE(b.count(name)) << name;
		EXPECT_TRUE(bytes == b.at(name)) << name << " differs";
	}
	ASSERT_EQ(simulate("--profile rural --seed 22 " + kSmall + "--out " + tmp.file("c"), out), 0) << out;
	EXPECT_NE(readFile(tmp.file("a/drive.rawlog")), readFile(tmp.file("c/drive.rawlog")));
}

TEST(SimulateTool, SceneChangesAreTheSeedsAndRecordedInTheWorldFile)
{
	// Parked cars that come and go, traffic and pedestrians: the same on
	// every run of the seed, and a different drive from the still scene.
	TempDir tmp;
	std::string out;
	for (const char* run : {"a", "b"})
		ASSERT_EQ(simulate("--profile urban --seed 21 " + kSmall + "--out " + tmp.file(run), out), 0) << out;
	ASSERT_EQ(simulate("--profile urban --seed 21 --static-scene " + kSmall + "--out " + tmp.file("still"), out), 0)
		<< out;
	EXPECT_TRUE(readFile(tmp.file("a/drive.rawlog")) == readFile(tmp.file("b/drive.rawlog")));
	EXPECT_FALSE(readFile(tmp.file("a/drive.rawlog")) == readFile(tmp.file("still/drive.rawlog")));
	const std::string changing = readFile(tmp.file("a/world.json")), still = readFile(tmp.file("still/world.json"));
	EXPECT_NE(changing.find("\"scene_changes\": {\"enabled\": true, \"parking_stay_s\": 600.000000"), std::string::npos);
	EXPECT_NE(still.find("\"scene_changes\": {\"enabled\": false"), std::string::npos);
	for (const char* key : {"\"vehicles\": ", "\"pedestrians\": "})
	{
		const size_t at = changing.find(key);
		ASSERT_NE(at, std::string::npos) << key;
		EXPECT_GT(std::stoi(changing.substr(at + std::string(key).size())), 10) << key;
		EXPECT_NE(still.find(std::string(key) + "0,"), std::string::npos) << key;
	}
}

TEST(SimulateTool, DriveReadsBackWithPairedFramesOdometryGpsAndTruth)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile urban --seed 5 " + kSmall + "--out " + tmp.path(), out), 0) << out;
	EXPECT_NE(out.find("drive.rawlog: 6 frames"), std::string::npos) << out;

	DriveReaderOptions opts;
	opts.gps.origin = "fixed";	// the simulator's default origin
	opts.gps.origin_latitude_deg = 50.2667;
	opts.gps.origin_longitude_deg = -111.1667;
	opts.gps.origin_height_m = 750;
	DriveReader reader(tmp.file("drive.rawlog"), opts);
	std::vector<SensorFrame> frames;
	const DriveSummary summary = reader.read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	ASSERT_EQ(frames.size(), 6u);
	EXPECT_EQ(summary.frames_with_both, 6u);
	const Trajectory truth = readTumTrajectory(tmp.file("ground_truth.txt"));
	ASSERT_EQ(truth.size(), 6u);
	for (size_t i = 0; i < frames.size(); i++)
	{
		const SensorFrame& f = frames[i];
		EXPECT_NEAR(f.timestamp_s, truth.poses()[i].timestamp_s, 1e-6);
		ASSERT_TRUE(f.lidar && f.stereo);
		EXPECT_EQ(f.lidar->lidar_model, "PLACEREC_SIM_HDL64E");
		EXPECT_EQ(f.lidar->rows, 64);
		EXPECT_GT(f.lidar->size(), 5000u);
		EXPECT_EQ(f.stereo->left.cols, 320);
		EXPECT_EQ(f.stereo->right.rows, 240);
		EXPECT_NEAR(f.stereo->baseline_m, 0.24, 1e-9);
		EXPECT_NEAR(f.stereo->fx, 160.0 / std::tan(22.5 * M_PI / 180), 1e-6);
	}
	// Odometry at 10 Hz drifts from the truth but stays close over 2.5 s.
	EXPECT_GE(reader.odometry().size(), 25u);
	const auto& odo_end = reader.odometry().poses().back().pose;
	const auto& gt_end = truth.poses().back().pose;
	const auto& gt_start = truth.poses().front().pose;
	EXPECT_NEAR(std::hypot(odo_end.x, odo_end.y), std::hypot(gt_end.x - gt_start.x, gt_end.y - gt_start.y), 0.5);
	// GPS: metre-level noise around the truth (the antenna is 2.2 m up).
	ASSERT_GE(reader.gpsTrack().size(), 3u);
	for (const StampedPose& fix : reader.gpsTrack().poses())
	{
		const auto gt = truth.interpolate(fix.timestamp_s);
		ASSERT_TRUE(gt.has_value());
		EXPECT_LT(std::hypot(fix.pose.x - gt->x, fix.pose.y - gt->y), 8.0);
	}
	const std::string world = readFile(tmp.file("world.json"));
	for (const char* key : {"\"profile\": \"urban\"", "\"network\"", "\"roundabout\"", "\"revisits\"",
							"\"opposite_direction\"", "\"twin_of\"", "\"elevation_deg\"", "\"runs\""})
		EXPECT_NE(world.find(key), std::string::npos) << key;
}

/** The KITTI profile against the calibration of KITTI's odometry sequences
 * (tests/data/kitti00/calib.txt) and the size of its sweeps there. */
TEST(SimulateTool, KittiProfileHasKittisCameraLidarAndRate)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile kitti --seed 5 --max-frames 3 --image-format jpg --out " + tmp.path(), out), 0)
		<< out;
	DriveReader reader(tmp.file("drive.rawlog"), DriveReaderOptions{});
	std::vector<SensorFrame> frames;
	reader.read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	ASSERT_EQ(frames.size(), 3u);
	const double fx = 7.188560e+02, baseline_px = 3.861448e+02;
	for (const SensorFrame& f : frames)
	{
		ASSERT_TRUE(f.lidar && f.stereo);
		EXPECT_EQ(f.lidar->rows, 64);
		// KITTI 00's sweeps 94, 95, 198, 199: 121,618 - 123,034 points.
		EXPECT_GT(f.lidar->size(), 110000u);
		EXPECT_LT(f.lidar->size(), 135000u);
		EXPECT_NEAR(f.lidar->sensor_pose_on_vehicle.z, 1.73, 1e-9);
		EXPECT_EQ(f.stereo->left.cols, 1241);
		EXPECT_EQ(f.stereo->left.rows, 376);
		EXPECT_NEAR(f.stereo->fx, fx, 1e-6);
		EXPECT_NEAR(f.stereo->baseline_m, baseline_px / fx, 1e-9);
		EXPECT_NEAR(f.stereo->left_camera_pose_on_vehicle.z, 1.65, 1e-9);
	}
	EXPECT_NEAR(frames[1].timestamp_s - frames[0].timestamp_s, 0.1, 1e-6) << "10 Hz";
	const std::string world = readFile(tmp.file("world.json"));
	for (const char* key : {"\"profile\": \"urban\"", "\"sensor_rig\": \"kitti\"", "\"image_size\": [1241, 376]"})
		EXPECT_NE(world.find(key), std::string::npos) << key;
}

/** KITTI's 10 Hz taken every 5 m of odometry ([frame_grouping]
 * min_spacing_m), each taken sweep's local map from the sweeps beside it
 * that were not taken. */
TEST(SimulateTool, KittiRateFramesAreTakenByDistanceDriven)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile kitti --seed 6 --max-frames 40 --camera off --out " + tmp.path(), out), 0) << out;
	DriveReaderOptions o;
	o.grouping.min_spacing_m = 5;
	DriveReader reader(tmp.file("drive.rawlog"), o);
	std::vector<SensorFrame> frames;
	const DriveSummary summary = reader.read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	ASSERT_GE(frames.size(), 3u);
	EXPECT_EQ(summary.frames, frames.size());
	EXPECT_EQ(summary.frames + summary.frames_not_taken, 40u);
	EXPECT_EQ(summary.frames_taken_without_odometry, 0u);
	const Trajectory truth = readTumTrajectory(tmp.file("ground_truth.txt"));
	for (size_t i = 0; i < frames.size(); i++)
	{
		EXPECT_EQ(frames[i].index, i);
		ASSERT_TRUE(frames[i].lidar);
		EXPECT_FALSE(frames[i].lidar->neighbour_points_sensor.empty()) << "frame " << i;
		if (i == 0) continue;
		const auto a = truth.interpolate(frames[i - 1].timestamp_s), b = truth.interpolate(frames[i].timestamp_s);
		ASSERT_TRUE(a && b);
		// Odometry's scale is within a few per cent; a frame is at most
		// 1 m of driving (at 10 Hz) past the spacing.
		const double d = std::hypot(b->x - a->x, b->y - a->y);
		EXPECT_GT(d, 4.7) << "frame " << i;
		EXPECT_LT(d, 6.3) << "frame " << i;
	}
}

TEST(SimulateTool, LightingProfileWritesOneRunPerHourOverTheSameLoop)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile lighting --seed 2 --hours 9,21 --max-frames 2 --image-size 160x120 "
					   "--lidar vlp16 --azimuth-resolution 2 --out " + tmp.path(), out), 0) << out;
	const Trajectory t9 = readTumTrajectory(tmp.file("hour_09/ground_truth.txt"));
	const Trajectory t21 = readTumTrajectory(tmp.file("hour_21/ground_truth.txt"));
	ASSERT_EQ(t9.size(), 2u);
	ASSERT_EQ(t21.size(), 2u);
	// Same places, twelve hours apart.
	EXPECT_NEAR(t21.poses()[1].timestamp_s - t9.poses()[1].timestamp_s, 12 * 3600.0, 1e-6);
	EXPECT_NEAR(t21.poses()[1].pose.x, t9.poses()[1].pose.x, 1e-9);
	EXPECT_TRUE(fs::exists(tmp.file("hour_21/drive_Images/STEREO_000001_left.png")));
	EXPECT_NE(readFile(tmp.file("world.json")).find("hour_21/drive.rawlog"), std::string::npos);
}

TEST(SimulateTool, LightingRunsAtFractionalHoursGetTheirOwnFolders)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile lighting --seed 2 --hours 9.25,9.5 --max-frames 1 --camera off "
					   "--lidar vlp16 --azimuth-resolution 2 --out " + tmp.path(), out), 0) << out;
	EXPECT_TRUE(fs::exists(tmp.file("hour_09_15/drive.rawlog"))) << out;
	EXPECT_TRUE(fs::exists(tmp.file("hour_09_30/drive.rawlog"))) << out;
}

TEST(SimulateTool, PointCloudFormatIsReadAsLidarFrames)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(simulate("--profile rural --seed 3 --max-frames 2 --camera off --lidar hdl32e --lidar-format pointcloud "
					   "--azimuth-resolution 0.5 --out " + tmp.path(), out), 0) << out;
	std::vector<SensorFrame> frames;
	DriveReader(tmp.file("drive.rawlog"), {}).read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	ASSERT_EQ(frames.size(), 2u);
	ASSERT_TRUE(frames[0].lidar.has_value());
	EXPECT_FALSE(frames[0].stereo.has_value());
	EXPECT_GT(frames[0].lidar->size(), 3000u);
	EXPECT_NEAR(frames[0].lidar->sensor_pose_on_vehicle.z, 2.0, 1e-6);
}

TEST(SimulateTool, BadOptionsAreRefusedBeforeAnyWork)
{
	TempDir tmp;
	struct Case
	{
		std::string args, message;
	};
	const std::string out_dir = " --out " + tmp.file("never");
	const Case cases[] = {
		{"--profile suburban --seed 1" + out_dir, "unknown profile 'suburban'"},
		{"--profile urban --seed x" + out_dir, "--seed must be a non-negative integer"},
		{"--profile urban --seed 1 --rate 0" + out_dir, "frame rate must be positive"},
		{"--profile urban --seed 1 --rate -2" + out_dir, "frame rate must be positive"},
		{"--profile urban --seed 1 --lidar hdl0" + out_dir, "unknown lidar model 'hdl0'"},
		{"--profile urban --seed 1 --lidar none --camera off" + out_dir, "nothing to simulate"},
		{"--profile urban --seed 1 --image-size 640by480" + out_dir, "--image-size must look like 640x480"},
		{"--profile urban --seed 1 --hours 9" + out_dir, "--hours is for --profile lighting"},
		{"--profile urban --seed 1 --colour red" + out_dir, "colour"},
		{"--profile kittti --seed 1" + out_dir, "or kitti"},
		{"--profile urban --rig kitty --seed 1" + out_dir, "unknown sensor rig 'kitty' (valid: reference, kitti)"},
		{"--profile urban --seed 1 --parking-stay 0" + out_dir, "parking stay must be positive"},
		{"--profile urban --seed 1 --traffic-headway -5" + out_dir, "headways must be positive"},
	};
	for (const Case& c : cases)
	{
		std::string out;
		EXPECT_EQ(simulate(c.args, out), 2) << c.args << "\n" << out;
		EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\n" << out;
	}
	EXPECT_FALSE(fs::exists(tmp.file("never")));
	// An output folder that cannot be created or written.
	writeFile(tmp.file("a_file"), "x");
	std::string out;
	EXPECT_EQ(simulate("--profile urban --seed 1 --out " + tmp.file("a_file/sub"), out), 2) << out;
	EXPECT_NE(out.find("cannot create output folder"), std::string::npos) << out;
}

TEST(SimulateTool, InterruptedRunLeavesNoRawlogUnderTheFinalName)
{
	TempDir tmp;
	std::string out;
	// Killed (no chance to clean up) once it has written its first images,
	// long before the 400 frames are done.
	runCommand("(" + binPath("placerec-rawlog") + " simulate --profile urban --seed 1 --max-frames 400 --out " +
				   tmp.path() + " & pid=$!; for i in $(seq 1200); do [ $(ls " + tmp.file("drive_Images") +
				   " 2>/dev/null | wc -l) -ge 4 ] && break; sleep 0.1; done; kill -9 $pid; wait $pid)",
			   out);
	EXPECT_TRUE(fs::exists(tmp.file("drive_Images"))) << out;
	EXPECT_FALSE(fs::exists(tmp.file("drive.rawlog")));
	EXPECT_FALSE(fs::exists(tmp.file("ground_truth.txt")));
	EXPECT_FALSE(fs::exists(tmp.file("world.json")));
}

TEST(SimulateTool, SampleDriveIsSmallAndRevisitsPlacesBothWays)
{
	const fs::path dir = fs::path(PLACEREC_SIM_SAMPLE_RAWLOG).parent_path();
	uintmax_t bytes = 0;
	for (const auto& e : fs::recursive_directory_iterator(dir))
		if (e.is_regular_file()) bytes += e.file_size();
	EXPECT_LT(bytes, 30u * 1000 * 1000);
	const Trajectory truth = readTumTrajectory((dir / "ground_truth.txt").string());
	EXPECT_GE(truth.size(), 150u);
	size_t same = 0, reverse = 0;
	const auto& p = truth.poses();
	for (size_t i = 0; i < p.size(); i++)
		for (size_t j = i + 1; j < p.size(); j++)
		{
			if (p[j].timestamp_s - p[i].timestamp_s <= 60) continue;
			if (std::hypot(p[i].pose.x - p[j].pose.x, p[i].pose.y - p[j].pose.y) > 5) continue;
			const double dh = std::abs(std::remainder(p[i].pose.yaw - p[j].pose.yaw, 2 * M_PI));
			same += dh < M_PI / 4;
			reverse += dh > 3 * M_PI / 4;
		}
	EXPECT_GT(same, 10u);
	EXPECT_GT(reverse, 10u);
}
