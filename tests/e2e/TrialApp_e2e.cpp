/* Multi-sensor place recognition (placerec). */
// The trials, shortened. The lighting trial on two hours of the shortest
// loop: the lidar stream recognises the 11:59 map at 21:00 as well as at
// 12:00, the video stream does not, and no hour has a false loop.
#include <gtest/gtest.h>
#include <placerec/app/CommandLine.h>
#include <placerec/eval/RunFolder.h>

#include <mrpt/config/CConfigFile.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "TestData.h"
#include "TrialApp.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

TEST(TrialApp, LidarRecognisesTheNoonMapAtNightAndVideoDoesNot)
{
	const TempDir dir;
	TrialApp app;
	std::ostringstream out;
	ASSERT_TRUE(app.initialize({"lighting", "--out", dir.file("t"), "--hours", "12,21", "--length", "800", "--quiet"}, out));
	ASSERT_EQ(app.run(out), 0);
	std::cout << out.str();
	const auto& hours = app.lighting();
	ASSERT_EQ(hours.size(), 2u);
	const LightingHour &noon = hours[0], &night = hours[1];
	ASSERT_GT(noon.queries, 50u);
	for (const auto& h : hours)
		for (const auto& c : h.columns) EXPECT_EQ(c.false_positives, 0u) << c.name << " at " << h.hour;
	const double lidar_noon = noon.column("lidar")->recall(noon.queries);
	const double lidar_night = night.column("lidar")->recall(night.queries);
	const double video_noon = noon.column("video")->recall(noon.queries);
	const double video_night = night.column("video")->recall(night.queries);
	EXPECT_GT(lidar_noon, 0.3);
	EXPECT_NEAR(lidar_night, lidar_noon, 0.1) << "lidar does not care for the light";
	EXPECT_GT(video_noon, 0.5);
	EXPECT_LT(video_night, video_noon / 2) << "the camera does";
	EXPECT_GE(night.column("OR")->recall(night.queries), lidar_night);
	for (const char* f : {"lighting.md", "lighting.json", "lighting.png"}) EXPECT_TRUE(fs::exists(dir.file(std::string("t/") + f))) << f;
	EXPECT_EQ(readFile(dir.file("t/lighting.png")).substr(1, 3), "PNG");
	EXPECT_NE(readFile(dir.file("t/lighting.md")).find("| 21:00 | "), std::string::npos);
}

// The urban trial, shortened to 80 frames: it runs the detector as a user
// would, at the configuration's threshold (0: every frame's hypotheses
// verified), judges the run there, and sweeps from there up.
TEST(TrialApp, RunsTheDetectorAtTheConfigurationsThresholdAndSweepsFromIt)
{
	const TempDir dir;
	TrialApp app;
	std::ostringstream out;
	ASSERT_TRUE(app.initialize({"urban", "--out", dir.file("t"), "--max-frames", "80", "--quiet"}, out));
	ASSERT_EQ(app.run(out), 0);
	const Evaluation& e = app.evaluation();
	EXPECT_EQ(e.options.loop_threshold, 0.0);
	mrpt::config::CConfigFile ini(dir.file("t/trial.ini"));
	EXPECT_EQ(ini.read_double("fabmap", "loop_probability_threshold", -1), 0.0);

	// Every loop the detector accepted is counted, stream by stream.
	std::map<std::string, size_t> accepted;
	for (const RunLoop& loop : readRunFolder(dir.file("t/run")).loops) accepted[loop.stream] += loop.accepted;
	for (const char* stream : {"video", "lidar"})
	{
		const auto* c = e.column(stream);
		ASSERT_NE(c, nullptr) << stream;
		EXPECT_EQ(c->true_positives + c->false_positives + c->unknown, accepted[stream]) << stream;
		EXPECT_EQ(c->false_positives, 0u) << stream;
	}
	EXPECT_GT(e.column("lidar")->reverse_true_positives, 10u) << "the trial's own drive revisits its streets both ways";
	const std::string sweep = readFile(dir.file("t/eval/threshold_sweep.md"));
	EXPECT_NE(sweep.find("\n| 0 | "), std::string::npos) << sweep;
	EXPECT_LT(sweep.find("\n| 0 | "), sweep.find("\n| 0.5 | ")) << sweep;
	EXPECT_NE(out.str().find("at FAB-MAP threshold 0:"), std::string::npos) << out.str();
}

TEST(TrialApp, BadOptionsAreRefusedBeforeAnyWork)
{
	const TempDir dir;
	auto refused = [&](const std::vector<std::string>& args) {
		TrialApp app;
		std::ostringstream out;
		try
		{
			app.initialize(args, out);
		}
		catch (const UsageError& e)
		{
			return std::string(e.what());
		}
		return std::string("accepted");
	};
	EXPECT_NE(refused({"suburban", "--out", dir.file("t")}).find("unknown trial 'suburban'"), std::string::npos);
	EXPECT_NE(refused({"urban", "--out", dir.file("t"), "--hours", "9"}).find("lighting trial"), std::string::npos);
	EXPECT_NE(refused({"lighting", "--out", dir.file("t"), "--hours", "11.9833333"}).find("the map's time"),
			  std::string::npos);
	EXPECT_NE(refused({"lighting", "--out", dir.file("t"), "--hours", "25"}).find("not an hour"), std::string::npos);
	EXPECT_NE(refused({"rural", "--out", dir.file("t"), "--sweep-from", "1"}).find("--sweep-from"), std::string::npos);
	EXPECT_NE(refused({"rural", "--out", dir.file("t"), "--sweep-from", "-0.1"}).find("--sweep-from"), std::string::npos);
	EXPECT_FALSE(fs::exists(dir.file("t"))) << "nothing was created";
}
