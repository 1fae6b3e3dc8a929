/* Multi-sensor place recognition (placerec). */
// placerec-detect end to end, on the bundled sample drive.
#include <gtest/gtest.h>
#include <placerec/app/CommandLine.h>
#include <placerec/config/OptionsBase.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogWriter.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "DetectApp.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }
}  // namespace

TEST(DetectApp, RunsOnTheSimulatedSampleByDefault)
{
	TempDir dir;
	std::string out;
	ASSERT_EQ(runCommand(binPath("placerec-detect") + " --out " + dir.file("run"), out), 0) << out;
	EXPECT_EQ(defaultSampleRawlog(), std::string(PLACEREC_SIM_SAMPLE_RAWLOG));
	EXPECT_NE(out.find("frames            155 (lidar+stereo 155, lidar only 0"), std::string::npos) << out;
	EXPECT_NE(out.find("ground truth for 155 frames"), std::string::npos) << out;
	const std::string csv = readFile(dir.file("run/frames.csv"));
	EXPECT_EQ(lines(csv), 156u);
	EXPECT_NE(csv.find("\n0,1782043200.000000,"), std::string::npos) << csv.substr(0, 300);
	const std::string report = readFile(dir.file("run/report.json"));
	EXPECT_NE(report.find("sample/urban/drive.rawlog"), std::string::npos);
	// Robust loop closure is on by default (see [pose_graph]). The sample
	// drive's loops are all true; at most one is rejected (2026-12-23: 36
	// -> 105, exact, at a frame whose odometry yaw is 3.5 degrees off in a
	// sharp turn, far beyond the odometry noise the graph assumes).
	EXPECT_NE(report.find("\"robust_loops\": \"dcs\""), std::string::npos) << report;
	EXPECT_TRUE(
		report.find("\"loops_rejected\": 0,") != std::string::npos ||
		report.find("\"loops_rejected\": 1,") != std::string::npos)
		<< report;
	EXPECT_NE(report.find("\"relative_pose_error_optimized\": {\"segments\": "), std::string::npos) << report;
	EXPECT_NE(out.find("relative error    "), std::string::npos) << out;
}

TEST(DetectApp, RunsOnTheKittiSampleAndWritesTheRunFolder)
{
	TempDir dir;
	std::string out;
	ASSERT_EQ(runCommand(binPath("placerec-detect") + " --rawlog " + PLACEREC_SAMPLE_RAWLOG + " --out " + dir.file("run"), out), 0) << out;
	EXPECT_NE(out.find("frames            4 (lidar+stereo 0, lidar only 4"), std::string::npos) << out;
	EXPECT_NE(out.find("100%"), std::string::npos) << "progress shows on the terminal: " << out;

	const std::string csv = readFile(dir.file("run/frames.csv"));
	EXPECT_EQ(lines(csv), 5u) << csv;
	EXPECT_NE(csv.find("\n0,9.745342,121618,"), std::string::npos) << csv;
	EXPECT_NE(csv.find("\n3,20.630960,122914,"), std::string::npos) << csv;
	EXPECT_NE(csv.find(",89.887,-52.680,4.118"), std::string::npos) << "ground truth of frame 199: " << csv;
	const std::string json = readFile(dir.file("run/report.json"));
	EXPECT_NE(json.find("\"frames\": 4"), std::string::npos) << json;
	EXPECT_NE(json.find("\"frames_with_ground_truth\": 4"), std::string::npos) << json;
	EXPECT_NE(json.find("kitti00_4frames.rawlog"), std::string::npos) << json;
}

TEST(DetectApp, BadConfigurationIsAnErrorNamingFileSectionAndKey)
{
	TempDir dir;
	writeFile(dir.file("bad.ini"), "[lidar_reading]\nmin_rang_m = 2\n");
	DetectApp app;
	std::ostringstream o;
	try
	{
		app.initialize({"--config", dir.file("bad.ini"), "--out", dir.file("run")}, o);
		FAIL();
	}
	catch (const OptionsError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(dir.file("bad.ini")), std::string::npos) << msg;
		EXPECT_NE(msg.find("min_rang_m"), std::string::npos) << msg;
		EXPECT_NE(msg.find("min_range_m"), std::string::npos) << "lists valid keys: " << msg;
	}
	EXPECT_THROW(app.initialize({"--rawlg", "x"}, o), UsageError);
}

TEST(DetectApp, AFailedRunLeavesEarlierResultsIntact)
{
	TempDir dir;
	DetectApp good;
	std::ostringstream o;
	ASSERT_TRUE(good.initialize({"--rawlog", PLACEREC_SAMPLE_RAWLOG, "--out", dir.file("run"), "--quiet"}, o));
	ASSERT_EQ(good.run(o), 0);
	const std::string before = readFile(dir.file("run/frames.csv"));

	// A copy of the sample drive whose first record is broken is no drive.
	std::string sample = readFile(PLACEREC_SAMPLE_RAWLOG);
	sample.replace(10, 64, std::string(64, '\x5A'));
	writeFile(dir.file("broken.rawlog"), sample);
	DetectApp bad;
	ASSERT_TRUE(bad.initialize({"--rawlog", dir.file("broken.rawlog"), "--out", dir.file("run"), "--quiet"}, o));
	try
	{
		bad.run(o);
		FAIL() << "broken rawlog accepted";
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find(dir.file("broken.rawlog")), std::string::npos) << e.what();
	}
	EXPECT_EQ(readFile(dir.file("run/frames.csv")), before);
	for (const auto& e : fs::directory_iterator(dir.file("run")))
		EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();

	DetectApp missing;
	ASSERT_TRUE(missing.initialize({"--rawlog", dir.file("none.rawlog"), "--out", dir.file("run"), "--quiet"}, o));
	EXPECT_THROW(missing.run(o), InputError);
	EXPECT_EQ(readFile(dir.file("run/frames.csv")), before);
}

// A recording cut part way (a power loss, a full disk) is the drive up to
// the cut: the run succeeds with a warning naming the byte, every output is
// complete for the frames read, report.json says the input was cut, and the
// loops found before the cut are those of the whole drive.
TEST(DetectApp, ACutRecordingGivesTheResultsOfTheDriveBeforeTheCut)
{
	TempDir dir;
	auto detect = [&](const std::string& rawlog, const std::string& run) {
		std::string out;
		EXPECT_EQ(runCommand(binPath("placerec-detect") + " --quiet --rawlog " + rawlog + " --out " + dir.file(run), out), 0)
			<< out;
		return out;
	};
	detect(PLACEREC_SIM_SAMPLE_RAWLOG, "full");
	const std::string sample = readFile(PLACEREC_SIM_SAMPLE_RAWLOG);
	writeFile(dir.file("cut.rawlog"), sample.substr(0, sample.size() / 2));
	fs::create_directory_symlink(fs::absolute(imagesDirectoryFor(PLACEREC_SIM_SAMPLE_RAWLOG)), dir.file("cut_Images"));
	const std::string out = detect(dir.file("cut.rawlog"), "cut");
	EXPECT_NE(out.find("warning: " + dir.file("cut.rawlog") + ": truncated rawlog: it ends inside entry"),
			  std::string::npos)
		<< out;
	EXPECT_NE(out.find("input             cut at entry"), std::string::npos) << out;
	EXPECT_EQ(out.find("===="), std::string::npos) << out;

	const std::string json = readFile(dir.file("cut/report.json"));
	EXPECT_NE(json.find("\"input_complete\": false"), std::string::npos) << json;
	EXPECT_NE(json.find("\"input_break\": {\"kind\": \"cut\", \"entry\": "), std::string::npos) << json;
	EXPECT_NE(readFile(dir.file("full/report.json")).find("\"input_complete\": true"), std::string::npos);
	EXPECT_FALSE(fs::exists(dir.file("cut/loops.csv.partial")));

	// The frames up to the cut are the whole drive's first ones.
	auto rows = [](const std::string& csv) {
		std::vector<std::string> r;
		std::istringstream in(csv);
		for (std::string line; std::getline(in, line);) r.push_back(line);
		return r;
	};
	const auto full_frames = rows(readFile(dir.file("full/frames.csv")));
	const auto cut_frames = rows(readFile(dir.file("cut/frames.csv")));
	const size_t frames = cut_frames.size() - 1;
	EXPECT_GT(frames, 40u);
	EXPECT_LT(frames, full_frames.size() - 40);
	EXPECT_NE(json.find("\"frames\": " + std::to_string(frames) + ","), std::string::npos) << json;
	auto firstColumns = [](const std::string& row) {  // frame, time, points (ground truth is beside the original)
		size_t p = 0;
		for (int k = 0; k < 3; k++) p = row.find(',', p) + 1;
		return row.substr(0, p);
	};
	for (size_t i = 1; i <= frames; i++) EXPECT_EQ(firstColumns(cut_frames[i]), firstColumns(full_frames[i]));

	// Every loop row of a query frame before the last two (whose local maps
	// miss the sweeps after the cut) is the whole drive's.
	const auto full_loops = rows(readFile(dir.file("full/loops.csv")));
	const std::string cut_loops = readFile(dir.file("cut/loops.csv"));
	size_t compared = 0;
	for (size_t i = 1; i < full_loops.size(); i++)
	{
		if (std::stoul(full_loops[i]) + 2 >= frames) continue;
		compared++;
		EXPECT_NE(cut_loops.find(full_loops[i] + "\n"), std::string::npos) << full_loops[i];
	}
	EXPECT_GT(compared, 20u);
}
