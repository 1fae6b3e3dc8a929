/* Multi-sensor place recognition (placerec). */
// The online loop closer on the simulated sample drive with the default
// model: the trajectory it corrects while driving, against the drive's
// exact ground truth and against the end-of-drive solution; and
// placerec-detect's loop rows on disk before the drive ends.
#include <gtest/gtest.h>
#include <mrpt/core/format.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/ModelFiles.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/slam/DriveLoopCloser.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "DetectApp.h"
#include "TestData.h"

extern char** environ;

using namespace placerec;
using namespace placerec::test;

namespace
{
/** The odometry at the stamps of `estimate` (the same poses judged). */
Trajectory odometryAt(const Trajectory& estimate, const Trajectory& odometry)
{
	Trajectory out;
	for (const auto& p : estimate.poses())
		if (const auto o = odometry.poseNear(p.timestamp_s, kOdometryMaxGapS)) out.append(p.timestamp_s, *o);
	return out;
}

size_t acceptedRows(const std::string& csv_path)
{
	std::ifstream in(csv_path);
	std::string line;
	size_t n = 0;
	std::getline(in, line);	 // header
	while (std::getline(in, line))
	{
		// query_frame,match_frame,query_time,match_time,stream,probability,inliers,accepted,...
		std::istringstream row(line);
		std::string field;
		for (int k = 0; k < 8 && std::getline(row, field, ','); k++)
			if (k == 7 && field == "1") n++;
	}
	return n;
}
}  // namespace

TEST(DriveLoopCloser, CorrectsTheTrajectoryWhileDriving)
{
	const std::string rawlog = PLACEREC_SIM_SAMPLE_RAWLOG;
	const Trajectory truth =
		readTumTrajectory((std::filesystem::path(rawlog).parent_path() / "ground_truth.txt").string());
	LoopDetectorSettings settings;
	settings.load(*openAppConfig(defaultConfigPath()));
	PoseGraphOptions graph_options;
	graph_options.load(*openAppConfig(defaultConfigPath()));
	graph_options.optimise_every_loops = 10;
	DriveLoopCloser closer(settings.makeDetector(defaultModelPath()), settings.verification, graph_options);

	DriveReader reader(rawlog, settings.reading);
	size_t optimisations = 0, edges = 0, first_loop_frame = 0;
	double last_online_rmse = 0, last_odometry_rmse = 0;
	reader.read([&](SensorFrame& f) {
		const ClosedFrame c = closer.process(f, reader.odometrySoFar());
		ASSERT_TRUE(c.detection);
		if (c.loop_edges_added && edges == 0) first_loop_frame = f.index;
		edges += c.loop_edges_added;
		if (!c.optimised) return;
		optimisations++;
		// Judged over the frames placed so far, against the odometry at
		// the same frames.
		const Trajectory online = closer.trajectory();
		last_online_rmse = absoluteTrajectoryError(online, truth).rmse_m;
		last_odometry_rmse = absoluteTrajectoryError(odometryAt(online, reader.odometrySoFar()), truth).rmse_m;
		std::cout << mrpt::format(
			"frame %zu: %zu loop edges, online estimate of %zu poses %.3f m from the truth (odometry %.3f m), "
			"optimised in %.1f ms\n",
			f.index, edges, online.size(), last_online_rmse, last_odometry_rmse, c.optimised->milliseconds);
	});
	const DrivePoseGraph& online = closer.onlineGraph();
	EXPECT_EQ(online.chain_source, ChainSource::Odometry);
	EXPECT_EQ(online.loop_edges, edges);
	EXPECT_GE(closer.loops().size(), 50u) << "the sample drive revisits its streets";
	EXPECT_LT(first_loop_frame, closer.frameTimes().size() / 2) << "the first loop closes before the drive is half over";
	EXPECT_EQ(optimisations, closer.onlineOptimisations());
	EXPECT_EQ(optimisations, edges / 10) << "one optimisation per 10 loop edges";
	// While driving, the corrected trajectory is better than the odometry.
	EXPECT_LT(last_online_rmse, 0.5 * last_odometry_rmse);

	// The end: the whole drive's graph, every loop in it, solved from the
	// odometry; the online graph, solved once more from its own estimate,
	// reaches the same solution.
	DrivePoseGraph end = closer.finish(reader.odometry());
	EXPECT_EQ(end.chain_source, ChainSource::Odometry);
	EXPECT_EQ(end.loop_edges + end.loops_without_nodes, closer.loops().size());
	end.graph.optimise();
	const Trajectory solved = end.graph.trajectory();
	const double end_rmse = absoluteTrajectoryError(solved, truth).rmse_m;
	const Trajectory before_end = closer.trajectory();
	std::cout << mrpt::format("end: %zu poses %.3f m from the truth, the online estimate %.3f m\n", solved.size(),
							  end_rmse, absoluteTrajectoryError(before_end, truth).rmse_m);
	EXPECT_LT(end_rmse, 0.3);
	EXPECT_GE(solved.size(), before_end.size());
	EXPECT_LT(absoluteTrajectoryError(before_end, truth).rmse_m, end_rmse + 0.2)
		<< "the online estimate, a few frames behind, is close to the end's";
}

// placerec-detect hands each frame's loop rows to loops.csv.partial as it
// finds them: a user (or a SLAM back end tailing the file) sees the first
// loops while the rawlog is still being read.
TEST(DetectApp, WritesLoopRowsWhileTheDriveIsRead)
{
	TempDir dir;
	const std::string out_dir = dir.file("run");
	const std::string bin = binPath("placerec-detect");
	std::vector<std::string> args{bin, "--rawlog", PLACEREC_SIM_SAMPLE_RAWLOG, "--out", out_dir, "--quiet"};
	std::vector<char*> argv;
	for (auto& a : args) argv.push_back(a.data());
	argv.push_back(nullptr);
	pid_t pid = 0;
	ASSERT_EQ(posix_spawn(&pid, bin.c_str(), nullptr, nullptr, argv.data(), environ), 0);
	const std::string partial = out_dir + "/loops.csv.partial";
	size_t seen_running = 0;
	int status = 0;
	bool exited = false;
	const auto start = std::chrono::steady_clock::now();
	while (std::chrono::steady_clock::now() - start < std::chrono::minutes(10))
	{
		// Read first, then ask whether it is still running: rows read
		// before the process is seen alive were written mid-run.
		const size_t rows = std::filesystem::exists(partial) ? acceptedRows(partial) : 0;
		if (waitpid(pid, &status, WNOHANG) == pid)
		{
			exited = true;
			break;
		}
		seen_running = std::max(seen_running, rows);
		if (seen_running >= 5) break;
		std::this_thread::sleep_for(std::chrono::milliseconds(200));
	}
	EXPECT_GE(seen_running, 5u) << "accepted loop rows on disk while placerec-detect was still reading the drive";
	if (!exited) ASSERT_EQ(waitpid(pid, &status, 0), pid);
	ASSERT_TRUE(WIFEXITED(status));
	EXPECT_EQ(WEXITSTATUS(status), 0);
	EXPECT_FALSE(std::filesystem::exists(partial)) << "renamed to loops.csv at the end";
	EXPECT_GE(acceptedRows(out_dir + "/loops.csv"), seen_running);
	const std::string report = readFile(out_dir + "/report.json");
	EXPECT_NE(report.find("\"online_optimisations\": "), std::string::npos) << report;
	EXPECT_EQ(report.find("\"online_optimisations\": 0,"), std::string::npos) << "optimised while driving";
}
