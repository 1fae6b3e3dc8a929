/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/DriveReader.h>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

TEST(DriveReader, ActionsSensoryFramesRawlogGivesItsOdometry)
{
	// mrpt-common's indoor drive: 2D laser scans (not a stream of ours) and
	// 224 odometry actions.
	DriveReader reader(mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog"), {});
	size_t frames = 0;
	const DriveSummary s = reader.read([&](SensorFrame&) { frames++; });
	EXPECT_EQ(frames, 0u);
	EXPECT_EQ(s.odometry_records, 224u);
	EXPECT_EQ(s.ignored_records, 225u);
	ASSERT_EQ(reader.odometry().size(), 224u);
	// The robot drove one loop of the faculty building: tens of metres away
	// from its start at some point, and odometry time is increasing.
	double far = 0;
	for (const auto& p : reader.odometry().poses()) far = std::max(far, std::hypot(p.pose.x, p.pose.y));
	EXPECT_GT(far, 10.0);
	EXPECT_LT(far, 200.0);
}

TEST(DriveReader, GpsRecordsBecomeALocalEnuTrackOfOneReceiver)
{
	DriveReader reader(mrptDataset("test_rtk_path.rawlog"), {});
	const DriveSummary s = reader.read([](SensorFrame&) {});
	// Three receivers record; the first one met is used.
	EXPECT_GT(s.gps_fixes, 70u);
	EXPECT_LT(s.gps_fixes, 310u);
	ASSERT_EQ(reader.gpsTrack().size(), s.gps_fixes);
	const auto& first = reader.gpsTrack().poses().front().pose;
	EXPECT_NEAR(first.x, 0, 1e-6);
	EXPECT_NEAR(first.y, 0, 1e-6);
	double far = 0;
	for (const auto& p : reader.gpsTrack().poses()) far = std::max(far, std::hypot(p.pose.x, p.pose.y));
	EXPECT_GT(far, 1.0) << "the vehicle moves";
	EXPECT_LT(far, 1000.0) << "a 76 s drive stays local";
}

TEST(DriveReader, LabelFilterSelectsTheLidar)
{
	DriveReaderOptions opts;
	opts.grouping.lidar_sensor_label = "NOT_THIS_ONE";
	DriveReader reader(mrptDataset("test_velodyne_VLP16.rawlog"), opts);
	size_t frames = 0;
	const DriveSummary s = reader.read([&](SensorFrame&) { frames++; });
	EXPECT_EQ(frames, 0u);
	EXPECT_EQ(s.ignored_records, 1u);

	DriveReader all(mrptDataset("test_velodyne_VLP16.rawlog"), {});
	std::vector<size_t> points;
	all.read([&](SensorFrame& f) { points.push_back(f.lidar->size()); });
	EXPECT_EQ(points, (std::vector<size_t>{11305}));
}

// A cut rawlog: without a handler the break is an error naming the file;
// with one, the drive is what came before it, with its odometry, and the
// summary and the handler say where it broke.
TEST(DriveReader, ACutRawlogIsTheDriveBeforeTheCutWhenAskedFor)
{
	TempDir dir;
	const std::string gz = readFile(mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog"));
	const std::string cut = dir.file("cut.rawlog");
	writeFile(cut, gz.substr(0, gz.size() / 2));

	DriveReader strict(cut, {});
	try
	{
		strict.read([](SensorFrame&) {});
		FAIL() << "a cut rawlog read as whole";
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find(cut + ": truncated rawlog"), std::string::npos) << e.what();
	}

	DriveReader lenient(cut, {});
	std::vector<RawlogBreak> told;
	lenient.onBrokenRawlog([&](const RawlogBreak& b) { told.push_back(b); });
	const DriveSummary s = lenient.read([](SensorFrame&) {});
	ASSERT_TRUE(s.rawlog_break.has_value());
	ASSERT_EQ(told.size(), 1u);
	EXPECT_EQ(told[0].entry, s.rawlog_break->entry);
	EXPECT_EQ(s.rawlog_break->kind, RawlogBreakKind::Cut);
	EXPECT_GT(s.odometry_records, 100u);
	EXPECT_LT(s.odometry_records, 224u);
	EXPECT_EQ(lenient.odometry().size(), s.odometry_records) << "the odometry before the cut is kept";
}
