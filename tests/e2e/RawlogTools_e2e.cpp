/* Multi-sensor place recognition (placerec). */
// placerec-rawlog end to end: the real executable on real data.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3DQuat.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/KittiFiles.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/TumFile.h>
#include <placerec/obs/CObservationAppearance.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
const std::vector<std::string> kFrames = {"000094", "000095", "000198", "000199"};

int rawlogTool(const std::string& args, std::string& out)
{
	return runCommand(binPath("placerec-rawlog") + " " + args, out);
}

std::vector<SensorFrame> readFrames(const std::string& rawlog, DriveReaderOptions opts = {})
{
	opts.lidar.min_range_m = 0;  // keep every point to compare with the source
	std::vector<SensorFrame> frames;
	DriveReader(rawlog, opts).read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	return frames;
}

/** ground_truth.txt rows: frame t x y z qx qy qz qw. */
std::vector<std::vector<double>> sharedGroundTruth()
{
	std::ifstream f(dataPath("kitti00/ground_truth.txt"));
	std::vector<std::vector<double>> rows;
	std::string line;
	while (std::getline(f, line))
	{
		if (line.empty() || line[0] == '#') continue;
		std::istringstream ss(line);
		std::vector<double> r(9);
		for (auto& v : r) ss >> v;
		rows.push_back(r);
	}
	return rows;
}

/** A copy of the KITTI test sequence with image_2/image_3 made from a real
 * stereo pair of mrpt-common, one per frame. */
void makeSequenceWithImages(const std::string& dir)
{
	fs::copy(dataPath("kitti00"), dir, fs::copy_options::recursive);
	fs::create_directories(dir + "/image_2");
	fs::create_directories(dir + "/image_3");
	const cv::Mat l = cv::imread(mrptDataset("stereo-calib/2_left.jpg"));
	const cv::Mat r = cv::imread(mrptDataset("stereo-calib/2_right.jpg"));
	for (const auto& f : kFrames)
	{
		cv::imwrite(dir + "/image_2/" + f + ".png", l);
		cv::imwrite(dir + "/image_3/" + f + ".png", r);
	}
}
}  // namespace

TEST(ImportKitti, LidarFramesReadBackIdenticallyWithTheirGroundTruth)
{
	TempDir dir;
	std::string out;
	ASSERT_EQ(
		rawlogTool(
			"import-kitti --sequence " + dataPath("kitti00") + " --frames 94,95,198,199 --sensors lidar --out " +
				dir.file("k.rawlog"),
			out),
		0)
		<< out;
	EXPECT_NE(out.find("489237 lidar points"), std::string::npos) << out;

	const auto frames = readFrames(dir.file("k.rawlog"));
	ASSERT_EQ(frames.size(), 4u);
	const auto gt_rows = sharedGroundTruth();
	for (size_t i = 0; i < 4; i++)
	{
		ASSERT_TRUE(frames[i].lidar);
		EXPECT_FALSE(frames[i].stereo);
		const LidarCloud source = readKittiBin(dataPath("kitti00/velodyne/" + kFrames[i] + ".bin"));
		EXPECT_EQ(frames[i].lidar->points_sensor, source.points_sensor) << kFrames[i];
		EXPECT_EQ(frames[i].lidar->intensity, source.intensity) << kFrames[i];
		EXPECT_NEAR(frames[i].timestamp_s, gt_rows[i][1], 1e-6);
	}
	EXPECT_EQ(frames[0].lidar->size(), 121618u);
	EXPECT_EQ(frames[1].lidar->size(), 121671u);
	EXPECT_EQ(frames[2].lidar->size(), 123034u);
	EXPECT_EQ(frames[3].lidar->size(), 122914u);

	const Trajectory gt = readTumTrajectory(dir.file("k_ground_truth.txt"));
	ASSERT_EQ(gt.size(), 4u);
	for (size_t i = 0; i < 4; i++)
	{
		const auto& p = gt.poses()[i];
		const mrpt::poses::CPose3DQuat q{mrpt::poses::CPose3D(p.pose)};
		EXPECT_NEAR(p.timestamp_s, gt_rows[i][1], 1e-6);
		for (int k = 0; k < 3; k++) EXPECT_NEAR(q[k], gt_rows[i][2 + k], 2e-6) << "frame " << kFrames[i];
		// Same rotation (q and -q are the same).
		const double dot = q.quat().x() * gt_rows[i][5] + q.quat().y() * gt_rows[i][6] +
			q.quat().z() * gt_rows[i][7] + q.quat().r() * gt_rows[i][8];
		EXPECT_NEAR(std::abs(dot), 1.0, 1e-8);
	}
}

TEST(ImportKitti, StereoPairsAreStoredExternallyAndPairedWithTheirScans)
{
	TempDir dir;
	makeSequenceWithImages(dir.file("seq"));
	std::string out;
	ASSERT_EQ(
		rawlogTool("import-kitti --sequence " + dir.file("seq") + " --frames 94,198 --out " + dir.file("s.rawlog"), out),
		0)
		<< out;
	EXPECT_TRUE(fs::exists(dir.file("s_Images/STEREO_000094_left.png")));
	const auto frames = readFrames(dir.file("s.rawlog"));
	ASSERT_EQ(frames.size(), 2u);
	for (const auto& f : frames)
	{
		ASSERT_TRUE(f.lidar);
		ASSERT_TRUE(f.stereo);
		EXPECT_EQ(f.stereo->left.cols, 1024);
		EXPECT_EQ(f.stereo->left.rows, 768);
		EXPECT_FALSE(f.stereo->rectified_here) << "KITTI pairs are rectified";
		EXPECT_NEAR(f.stereo->fx, 718.856, 1e-9);
		// Baseline of KITTI's colour cameras: the x distance between the
		// centres -K^-1 P.col(3) of P2 and P3 (0.533 m).
		const double c2x = -(45.38225 - 607.1928 * 3.779761e-03) / 718.856;
		const double c3x = -(-337.2877 - 607.1928 * 4.915215e-03) / 718.856;
		EXPECT_NEAR(f.stereo->baseline_m, c3x - c2x, 1e-9);
	}
	// The left colour camera looks forward: its optical axis (z) is the
	// vehicle's x axis, up to the calibration's small angles.
	const mrpt::poses::CPose3D cam(frames[0].stereo->left_camera_pose_on_vehicle);
	EXPECT_GT(cam.getRotationMatrix()(0, 2), 0.99);

	// Only the camera, only some frames.
	ASSERT_EQ(
		rawlogTool("import-kitti --sequence " + dir.file("seq") + " --frames 95 --sensors stereo --out " +
					   dir.file("c.rawlog"),
				   out),
		0)
		<< out;
	const auto cam_only = readFrames(dir.file("c.rawlog"));
	ASSERT_EQ(cam_only.size(), 1u);
	EXPECT_FALSE(cam_only[0].lidar);
	EXPECT_TRUE(cam_only[0].stereo);
}

TEST(ImportKitti, BadInputIsAClearErrorAndWritesNoRawlog)
{
	TempDir dir;
	makeSequenceWithImages(dir.file("seq"));
	std::string out;
	auto expectFailure = [&](const std::string& args, const std::string& file, const std::string& what) {
		const std::string rawlog = dir.file("bad.rawlog");
		const int rc = rawlogTool(args + " --out " + rawlog, out);
		EXPECT_EQ(rc, 1) << out;
		EXPECT_NE(out.find(file), std::string::npos) << out;
		EXPECT_NE(out.find(what), std::string::npos) << out;
		EXPECT_FALSE(fs::exists(rawlog)) << "a failed import leaves no rawlog";
	};
	const std::string seq = "import-kitti --sequence " + dir.file("seq");

	writeFile(dir.file("seq/image_3/000095.png"), "not an image");
	expectFailure(seq + " --frames 95", dir.file("seq/image_3/000095.png"), "does not decode");

	cv::imwrite(dir.file("seq/image_3/000198.png"), cv::Mat(50, 60, CV_8UC3, cv::Scalar(1, 2, 3)));
	expectFailure(seq + " --frames 198", "000198.png", "unequal sizes");

	const std::string bytes = readFile(dir.file("seq/velodyne/000199.bin"));
	writeFile(dir.file("seq/velodyne/000199.bin"), bytes.substr(0, bytes.size() - 5));
	expectFailure(seq + " --frames 199 --sensors lidar", dir.file("seq/velodyne/000199.bin"), "not a multiple of 16");

	expectFailure(seq + " --frames 250", "times.txt", "no timestamp for frame 250");

	fs::remove(dir.file("seq/calib.txt"));
	expectFailure(seq + " --frames 94", dir.file("seq/calib.txt"), "cannot open");

	EXPECT_EQ(rawlogTool("import-kitti --sequence " + dir.file("seq"), out), 2) << "no --out is a usage error";
	EXPECT_EQ(rawlogTool("import-kitti --sequense x --out y", out), 2);
	EXPECT_NE(out.find("unknown option --sequense"), std::string::npos) << out;
}

TEST(ImportClouds, ImportsBinAndPcdFilesWithPoses)
{
	TempDir dir;
	// Poses for the two files, TUM, from the shared ground truth.
	writeFile(
		dir.file("poses.txt"),
		"9.745342 81.638086 5.261151 2.272826 -0.010664202 -0.005277399 0.009567905 0.999883433\n"
		"20.527470 89.758626 -52.181868 4.093101 0.000343342 -0.014325160 -0.641592717 0.766911636\n");
	std::string out;
	ASSERT_EQ(
		rawlogTool(
			"import-clouds --out " + dir.file("c.rawlog") + " --poses " + dir.file("poses.txt") + " " +
				dataPath("kitti00/velodyne/000094.bin") + " " + dataPath("kitti00/velodyne/000198.bin"),
			out),
		0)
		<< out;
	const auto frames = readFrames(dir.file("c.rawlog"));
	ASSERT_EQ(frames.size(), 2u);
	EXPECT_EQ(frames[0].lidar->size(), 121618u);
	EXPECT_EQ(frames[1].lidar->size(), 123034u);
	EXPECT_NEAR(frames[1].timestamp_s, 20.52747, 1e-6);
	EXPECT_EQ(readTumTrajectory(dir.file("c_ground_truth.txt")).size(), 2u);

	// Poses that do not match the file count, and a truncated file.
	EXPECT_EQ(
		rawlogTool(
			"import-clouds --out " + dir.file("d.rawlog") + " --poses " + dir.file("poses.txt") + " " +
				dataPath("kitti00/velodyne/000094.bin"),
			out),
		1);
	EXPECT_NE(out.find("2 poses for 1 point-cloud files"), std::string::npos) << out;
	writeFile(dir.file("bad.bin"), std::string(30, '\0'));
	EXPECT_EQ(rawlogTool("import-clouds --out " + dir.file("e.rawlog") + " " + dir.file("bad.bin"), out), 1);
	EXPECT_NE(out.find(dir.file("bad.bin")), std::string::npos) << out;
	EXPECT_FALSE(fs::exists(dir.file("e.rawlog")));
}

TEST(RawlogInfo, ReportsSensorsCountsAndPipelineUse)
{
	std::string out;
	ASSERT_EQ(rawlogTool("info \"" + mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog") + "\"", out), 0)
		<< out;
	EXPECT_NE(out.find("entries: 449"), std::string::npos) << out;
	EXPECT_NE(out.find("mrpt::obs::CActionRobotMovement2D"), std::string::npos) << out;
	EXPECT_NE(out.find("odometry (increments)"), std::string::npos) << out;
	EXPECT_NE(out.find("225"), std::string::npos) << out;

	ASSERT_EQ(rawlogTool("info " + mrptDataset("test_velodyne_VLP16.rawlog"), out), 0) << out;
	EXPECT_NE(out.find("CObservationVelodyneScan"), std::string::npos);
	EXPECT_NE(out.find("lidar stream (VLP16, 11305 points in the first scan)"), std::string::npos) << out;

	EXPECT_EQ(rawlogTool("info /nonexistent.rawlog", out), 1);
	EXPECT_NE(out.find("/nonexistent.rawlog: rawlog file does not exist"), std::string::npos) << out;
	EXPECT_EQ(rawlogTool("frobnicate", out), 2);

	// A cut copy: what is before the cut, and where it broke.
	TempDir dir;
	const std::string gz = readFile(mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog"));
	writeFile(dir.file("cut.rawlog"), gz.substr(0, gz.size() / 2));
	ASSERT_EQ(rawlogTool("info " + dir.file("cut.rawlog"), out), 0) << out;
	EXPECT_NE(out.find("entries: 222\n"), std::string::npos) << out;
	EXPECT_NE(out.find("broken: truncated rawlog: it ends inside entry 222 (byte 246198 "), std::string::npos) << out;
	EXPECT_NE(out.find("odometry (increments)"), std::string::npos) << out;
}

TEST(StockMrptTools, RawlogEditReadsTheProjectsClassesThroughThePlugin)
{
	TempDir dir;
	const std::string rawlog = dir.file("bow.rawlog");
	{
		RawlogWriter w(rawlog);
		CObservationAppearance a;
		a.sensorLabel = "LIDAR_BOW";
		a.stream = "lidar";
		a.vocabulary_size = 64;
		a.word_ids = {1, 2, 40};
		a.timestamp = mrpt::Clock::fromDouble(100.0);
		w.write(a);
		a.timestamp = mrpt::Clock::fromDouble(100.5);
		w.write(a);
		w.close();
	}
	std::string out;
	ASSERT_EQ(runCommand("rawlog-edit --plugins " + std::string(PLACEREC_PLUGIN_PATH) + " -i " + rawlog + " --info", out), 0)
		<< out;
	EXPECT_EQ(out.find("not registered"), std::string::npos) << out;
	EXPECT_NE(out.find("Overall number of objects         : 2"), std::string::npos) << out;
	EXPECT_NE(out.find("LIDAR_BOW /      2"), std::string::npos) << out;
	// Without the plugin the same tool cannot read the file.
	runCommand("rawlog-edit -i " + rawlog + " --info", out);
	EXPECT_NE(out.find("'placerec::CObservationAppearance' which is not registered"), std::string::npos) << out;
}
