/* Multi-sensor place recognition (placerec). */
// The main job's acceptance: placerec-detect with the default model
// (trained at build time on urban seed 2 and rural seed 3) on simulated
// drives of seeds no other test uses, against their exact ground truth.
#include <gtest/gtest.h>
#include <mrpt/core/format.h>
#include <placerec/eval/Evaluation.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>

#include <algorithm>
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
const std::string kDriveOptions = " --rate 0.9 --speed 10 --azimuth-resolution 0.5 --image-format jpg";

std::string simulate(const TempDir& dir, const std::string& name, const std::string& args)
{
	std::string out;
	EXPECT_EQ(runCommand(binPath("placerec-rawlog") + " simulate " + args + " --out " + dir.file(name), out), 0) << out;
	return dir.file(name + "/drive.rawlog");
}

DetectSummary detect(const std::vector<std::string>& args, std::string& printed)
{
	DetectApp app;
	std::ostringstream out, warnings;
	EXPECT_TRUE(app.initialize(args, out));
	EXPECT_EQ(app.run(out, warnings), 0);
	printed = out.str() + warnings.str();
	return app.summary();
}

void print(const std::string& drive, const DetectSummary& s)
{
	for (const auto* c : {&s.streams[0], &s.streams[1], &s.fused})
		std::cout << mrpt::format(
			"%s %-6s tentative %3zu accepted %3zu (true %3zu, false %zu, reverse %zu), largest error of a true "
			"loop %.3f m %.2f deg\n",
			drive.c_str(), c->stream.c_str(), c->tentative_loops, c->accepted, c->accepted_true, c->accepted_false,
			c->accepted_reverse, c->max_translation_error_m, c->max_rotation_error_deg);
	std::cout << mrpt::format(
		"%s trajectory error (RMS) %.3f m with odometry, %.3f m optimised; %.1f s\n", drive.c_str(),
		s.error_odometry->rmse_m, s.error_optimised->rmse_m, s.seconds);
}

/** What every drive must show: no false loop from the lidar stream or
 * the fusion (a video loop's decision is its features' alone; those the
 * scans contradict stay out of the fusion and are checked by the caller),
 * the fusion at least as good as the lidar stream, and a better
 * trajectory. */
void expectAcceptance(const DetectSummary& s)
{
	ASSERT_EQ(s.streams.size(), 2u);
	EXPECT_EQ(s.streams[0].stream, "video");
	EXPECT_EQ(s.fusion, "or");
	for (const auto* c : {&s.streams[1], &s.fused})
	{
		EXPECT_EQ(c->accepted_false, 0u) << c->stream;
		EXPECT_EQ(c->accepted_true, c->accepted) << c->stream << ": every accepted loop has ground truth";
	}
	EXPECT_GE(s.fused.accepted_true, s.streams[1].accepted_true);
	EXPECT_GE(s.fused.accepted_true, 5u);
	ASSERT_TRUE(s.error_odometry && s.error_optimised);
	EXPECT_LT(s.error_optimised->rmse_m, s.error_odometry->rmse_m);
	EXPECT_EQ(s.loop_edges, s.fused.accepted) << "every accepted loop is an edge";
}

/** One held-out world: its profile, seed and route length, and the floors
 * its figures must reach (set a little under what was measured, so that a
 * change that loses recall fails here). */
struct HeldOutWorld
{
	const char* profile;
	int seed;
	int length_m;
	double or_recall_floor, lidar_same_direction_floor, lidar_reverse_floor;
	/** Of the video stream's same-direction revisits whose tentative loop
	 * was at a true place, the share it accepted. */
	double video_acceptance_floor;
};

void PrintTo(const HeldOutWorld& w, std::ostream* os) { *os << w.profile << w.seed; }

class LoopDetectionAcceptance : public ::testing::TestWithParam<HeldOutWorld>
{
};

/** The evaluator's recall breakdown row of a stream and direction. */
const RecallBreakdown& breakdownOf(const Evaluation& e, const std::string& stream, RevisitDirection d)
{
	for (const auto& b : e.breakdown)
		if (b.stream == stream && b.direction == d) return b;
	throw std::runtime_error("no breakdown for " + stream);
}
}  // namespace

// Worlds no test, training or README figure other than this table uses
// (training: urban 2, rural 3; thresholds were chosen on urban 301, 302 and
// rural 401, 402). Default configuration: the odometry gate off, so every
// decision is verification's.
TEST_P(LoopDetectionAcceptance, NoFalseLoopInAnyStreamAndRecallAboveItsFloor)
{
	const HeldOutWorld w = GetParam();
	TempDir dir;
	const std::string name = std::string(w.profile) + std::to_string(w.seed);
	const std::string rawlog = simulate(
		dir, name,
		mrpt::format("--profile %s --seed %d --length %d", w.profile, w.seed, w.length_m) + kDriveOptions);
	std::string printed;
	const DetectSummary s = detect({"--rawlog", rawlog, "--out", dir.file("run"), "--quiet"}, printed);
	print(name, s);
	expectAcceptance(s);

	// Recall and where it is lost, by the evaluator's definitions.
	const RunFolder run = readRunFolder(dir.file("run"));
	const Evaluation e = evaluateRun(run, readTumTrajectory(dir.file(name + "/ground_truth.txt")), {});
	const RecallBreakdown& video = breakdownOf(e, "video", RevisitDirection::Same);
	std::cout << mrpt::format(
		"%s video same-direction revisits: %zu tentative at a true place, %zu accepted\n", name.c_str(),
		video.tentative_true, video.accepted_true);
	ASSERT_GT(video.tentative_true, 0u);
	EXPECT_GE(double(video.accepted_true) / double(video.tentative_true), w.video_acceptance_floor);
	// Every column, video included: a loop with its transform off by more
	// than 1 m or 5 degrees counts as false. (Vision alone once accepted a
	// rare wrong transform, urban 105's 204 -> 21, 2.1 m off: far points
	// whose depth errors absorb a sideways shift, and a near point whose
	// stereo depth was wrong in one frame; the translation profile and the
	// inliers' 3-D consistency reject such loops.)
	for (const auto& c : e.columns)
	{
		EXPECT_EQ(c.false_positives, 0u) << c.name;
		EXPECT_EQ(c.wrong_transforms, 0u) << c.name;
	}
	for (const auto& b : e.breakdown)
		std::cout << mrpt::format(
			"%s %-5s %-14s revisits %3zu best true %3zu top-%d %3zu tentative %3zu accepted %3zu\n", name.c_str(),
			b.stream.c_str(), revisitDirectionName(b.direction), b.revisit_queries, b.best_candidate_true,
			e.options.breakdown_top_k, b.top_k_true, b.tentative_true, b.accepted_true);
	const auto* orc = e.column("OR");
	ASSERT_TRUE(orc);
	std::cout << mrpt::format("%s OR recall %.1f%%\n", name.c_str(), 100 * orc->recall());
	EXPECT_GE(orc->recall(), w.or_recall_floor);
	const auto& lidar = breakdownOf(e, "lidar", RevisitDirection::Same);
	ASSERT_GT(lidar.revisit_queries, 0u);
	EXPECT_GE(double(lidar.accepted_true) / double(lidar.revisit_queries), w.lidar_same_direction_floor);
	const auto& reverse = breakdownOf(e, "lidar", RevisitDirection::Reverse);
	ASSERT_GT(reverse.revisit_queries, 0u);
	EXPECT_GE(double(reverse.accepted_true) / double(reverse.revisit_queries), w.lidar_reverse_floor);
}

INSTANTIATE_TEST_SUITE_P(
	HeldOutWorlds, LoopDetectionAcceptance,
	::testing::Values(
		// Measured 2026-12-25 (evening) on drives whose sweeps are fired
		// over 0.1 s while the vehicle moves, deskewed by the reader from
		// the odometry (the default model trained again on such drives),
		// whose scenes change between visits (parked cars coming and going,
		// traffic, pedestrians: the simulator's SceneChanges), the
		// free-space check leaving out clusters the size of a car or a
		// person (scan_movable_length_m, scan_movable_height_m), SIFT at
		// contrast 0.02, every frame verifying FAB-MAP's 15 best lidar
		// candidates and 5 best video ones (FAB-MAP threshold and
		// hypothesis floor 0), the lidar local maps, slide rivals, mutual
		// stereo matches and the lidar stream's matches by both VD-LSD
		// descriptors (OR recall, lidar same-direction and reverse
		// accepted, of the revisits): urban 0.884 0.960 0.676, 0.736 0.754
		// 0.551, 0.794 0.879 0.493, 0.712 0.667 0.500, 0.842 0.885 0.656;
		// rural 0.762 0.789 0.658, 0.878 0.979 0.747, 0.897 0.941 0.712,
		// 0.904 0.992 0.714, 0.926 0.970 0.876. Video acceptance (of the
		// same-direction revisits whose tentative loop was at a true
		// place): urban 1.000 0.980 0.933 0.902 0.931, rural 1.000 0.957
		// 1.000 1.000 1.000. Each floor is 0.03 under its figure (the model
		// is deterministic; retraining on slightly different drives moved
		// single worlds by up to 0.12 with the ten together within 2%).
		HeldOutWorld{"urban", 101, 1360, 0.85, 0.93, 0.64, 0.97}, HeldOutWorld{"urban", 102, 1360, 0.70, 0.72, 0.52, 0.95},
		HeldOutWorld{"urban", 103, 1360, 0.76, 0.84, 0.46, 0.90}, HeldOutWorld{"urban", 104, 1360, 0.68, 0.63, 0.47, 0.87},
		HeldOutWorld{"urban", 105, 1360, 0.81, 0.85, 0.62, 0.90}, HeldOutWorld{"rural", 201, 2400, 0.73, 0.75, 0.62, 0.97},
		HeldOutWorld{"rural", 202, 2400, 0.84, 0.94, 0.71, 0.92}, HeldOutWorld{"rural", 203, 2400, 0.86, 0.91, 0.68, 0.97},
		HeldOutWorld{"rural", 204, 2400, 0.87, 0.96, 0.68, 0.97}, HeldOutWorld{"rural", 205, 2400, 0.89, 0.93, 0.84, 0.97}),
	[](const ::testing::TestParamInfo<HeldOutWorld>& i) {
		return std::string(i.param.profile) + std::to_string(i.param.seed);
	});

TEST(LoopDetection, RunFolderHoldsEveryOutputInItsFormat)
{
	TempDir dir;
	const std::string rawlog = simulate(dir, "d", "--profile urban --seed 21 --length 400 --max-frames 60" + kDriveOptions);
	std::string printed;
	const DetectSummary s = detect({"--rawlog", rawlog, "--out", dir.file("run")}, printed);
	const std::string loops = readFile(dir.file("run/loops.csv"));
	EXPECT_EQ(loops.substr(0, loops.find('\n')),
			  "query_frame,match_frame,query_time,match_time,stream,probability,inliers,accepted,reason,x,y,z,"
			  "roll_deg,pitch_deg,yaw_deg,hypotheses,hypothesis_rank,scan_check");
	EXPECT_FALSE(fs::exists(dir.file("run/loops.csv.partial")));
	// Each row: 18 columns; the fused rows repeat an accepted stream loop.
	std::istringstream rows(loops);
	std::string line;
	std::getline(rows, line);
	size_t fused = 0;
	while (std::getline(rows, line))
	{
		EXPECT_EQ(std::count(line.begin(), line.end(), ','), 17) << line;
		fused += line.find(",fused,") != std::string::npos;
	}
	EXPECT_EQ(fused, s.fused.accepted);
	for (const char* f : {"candidates.csv", "frames.csv", "trajectory.png", "trajectory_odometry.txt",
						  "trajectory_optimized.txt", "odometry.txt", "gps_enu.txt"})
		EXPECT_TRUE(fs::exists(dir.file(std::string("run/") + f))) << f;
	const std::string png = readFile(dir.file("run/trajectory.png"));
	EXPECT_EQ(png.substr(1, 3), "PNG");
	const std::string report = readFile(dir.file("run/report.json"));
	for (const char* key : {"\"streams\": [", "\"fused\": {", "\"pose_graph\": {\"chain\": \"odometry\"",
							"\"trajectory_error_odometry\"", "\"trajectory_error_optimized\"", "\"milliseconds\""})
		EXPECT_NE(report.find(key), std::string::npos) << key << "\n" << report;
	// MRPT's own graph-slam reads both graphs.
	for (const char* g : {"graph_odometry.graph", "graph_optimized.graph"})
	{
		std::string out;
		ASSERT_EQ(runCommand("graph-slam --3d --info -i " + dir.file(std::string("run/") + g), out), 0) << out;
		EXPECT_NE(out.find("Nodes count (in VERTEX2/3 entries) : " + std::to_string(s.graph_nodes)), std::string::npos)
			<< out;
		EXPECT_NE(out.find("Edge count                         : " + std::to_string(s.graph_edges)), std::string::npos)
			<< out;
	}
}

TEST(LoopDetection, BadFramesAreSkippedWithAWarningAndCounted)
{
	TempDir dir;
	const std::string rawlog = simulate(dir, "d", "--profile urban --seed 22 --length 400 --max-frames 10" + kDriveOptions);
	// One left image gone, another cut short.
	std::vector<fs::path> images;
	for (const auto& e : fs::directory_iterator(dir.file("d/drive_Images"))) images.push_back(e.path());
	std::sort(images.begin(), images.end());
	ASSERT_GE(images.size(), 8u);
	fs::remove(images[2]);
	const std::string bytes = readFile(images[5].string());
	writeFile(images[5].string(), bytes.substr(0, 100));
	std::string printed;
	const DetectSummary s = detect({"--rawlog", rawlog, "--out", dir.file("run"), "--quiet"}, printed);
	EXPECT_EQ(s.drive.bad_observations, 2u) << printed;
	EXPECT_EQ(s.drive.frames, 10u) << "the frames keep their lidar scans";
	EXPECT_EQ(s.streams[0].frames, 8u) << "the video stream ran on the others";
	EXPECT_NE(printed.find("warning: "), std::string::npos) << printed;
	EXPECT_NE(printed.find("observation skipped"), std::string::npos) << printed;
	EXPECT_NE(readFile(dir.file("run/report.json")).find("\"bad_observations_skipped\": 2"), std::string::npos);
}

TEST(LoopDetection, ARawlogWithOneSensorRunsThatStreamAlone)
{
	TempDir dir;
	std::string printed;
	const DetectSummary s = detect({"--rawlog", PLACEREC_SAMPLE_RAWLOG, "--out", dir.file("run"), "--quiet"}, printed);
	EXPECT_NE(printed.find("the rawlog has no stereo images: the video stream did not run"), std::string::npos)
		<< printed;
	EXPECT_EQ(s.streams[0].frames, 0u);
	EXPECT_EQ(s.streams[1].frames, 4u);
}

TEST(LoopDetection, AModelForOtherDescriptorsIsRefused)
{
	TempDir dir;
	const std::string model = fs::path(defaultModelPath()).parent_path().string();
	// The video vocabulary given for the lidar stream.
	writeFile(dir.file("swapped.ini"), "[model]\nformat = 1\nstreams = lidar\nlidar_vocabulary = " + model +
										   "/video.voc\nlidar_fabmap = " + model + "/video.fabmap\n");
	DetectApp app;
	std::ostringstream out;
	ASSERT_TRUE(app.initialize({"--model", dir.file("swapped.ini"), "--out", dir.file("run"), "--quiet"}, out));
	const std::string msg = inputErrorMessage([&] { app.run(out); });
	EXPECT_NE(msg.find("video.voc"), std::string::npos) << msg;
	EXPECT_NE(msg.find("'sift' descriptors, expected 'vdlsd'"), std::string::npos) << msg;
	EXPECT_FALSE(fs::exists(dir.file("run"))) << "refused before anything is written";

	// VD-LSD configured otherwise than the model was trained.
	writeFile(dir.file("bins.ini"), "[vdlsd]\nbins = 3\n");
	DetectApp other;
	ASSERT_TRUE(other.initialize({"--config", dir.file("bins.ini"), "--out", dir.file("run"), "--quiet"}, out));
	const std::string msg2 = inputErrorMessage([&] { other.run(out); });
	EXPECT_NE(msg2.find("lidar.voc"), std::string::npos) << msg2;

	writeFile(dir.file("not-a-model.ini"), "[fabmap]\n");
	DetectApp bad;
	ASSERT_TRUE(bad.initialize({"--model", dir.file("not-a-model.ini"), "--quiet"}, out));
	EXPECT_NE(inputErrorMessage([&] { bad.run(out); }).find("not a placerec model manifest"), std::string::npos);
}

TEST(LoopDetection, AnUnwritableOutputFolderFailsBeforeProcessing)
{
	TempDir dir;
	writeFile(dir.file("file"), "x");
	DetectApp app;
	std::ostringstream out;
	ASSERT_TRUE(app.initialize({"--out", dir.file("file/run"), "--quiet"}, out));
	try
	{
		app.run(out);
		FAIL() << "ran into an unwritable folder";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find("output folder cannot be created"), std::string::npos) << e.what();
		EXPECT_NE(std::string(e.what()).find(dir.file("file/run")), std::string::npos) << e.what();
	}
	EXPECT_EQ(app.summary().drive.frames, 0u) << "no frame was read";
}
