/* Multi-sensor place recognition (placerec). */
// The main job's rate at KITTI size: the simulator's KITTI profile (an
// HDL-64E sweep of about 120,000 points and a 1241x376 stereo pair a frame), through the loop detector with the default
// model (both streams in parallel, FAB-MAP, verification, scan refinement),
// on every core. The frames are simulated once and held in memory, so the
// rate excludes reading the rawlog; building each sweep's local map (the
// neighbours' ICP, done as the drive is read) is the part of reading that is
// the main job's, timed alone by BM_LocalMapKittiSize.
#include <benchmark/benchmark.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/eval/EvaluationOptions.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/NeighbourSweeps.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/pipeline/ModelFiles.h>
#include <placerec/slam/DriveLoopCloser.h>
#include <placerec/slam/PoseGraphOptions.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>

#include "DetectApp.h"
#include "TestData.h"

using namespace placerec;

namespace
{
/** Simulates the KITTI profile's drive of `seed` (frames at 2 Hz, 10 m/s)
 * into dir/d; its sweeps each alone, and its odometry. */
void simulateKittiDrive(const test::TempDir& dir, int seed, int length_m, size_t frames, const DriveReaderOptions& reading,
						std::vector<SensorFrame>& sweeps, Trajectory& odometry)
{
	std::string out;
	const std::string cmd = test::binPath("placerec-rawlog") + " simulate --profile kitti --seed " +
							std::to_string(seed) + " --length " + std::to_string(length_m) +
							" --rate 2 --speed 10 --max-frames " + std::to_string(frames) + " --out " + dir.file("d");
	if (test::runCommand(cmd, out) != 0) throw std::runtime_error("simulation failed: " + out);
	DriveReaderOptions alone = reading;
	alone.lidar.local_map_sweeps = 0;
	DriveReader reader(dir.file("d/drive.rawlog"), alone);
	reader.read([&](SensorFrame& f) { sweeps.push_back(f); });
	odometry = reader.odometry();
}

struct KittiSizeDrive
{
	test::TempDir dir;
	std::vector<SensorFrame> frames;
	/** The same frames, each sweep without its local map, and the drive's
	 * odometry (to build the maps again). */
	std::vector<SensorFrame> sweeps_alone;
	Trajectory odometry;
	LoopDetectorSettings settings;
	std::vector<StreamModel> models;

	KittiSizeDrive()
	{
		// 80 frames, about 5 m apart (slower in corners): seed 31's first
		// block loop (272 m). Only frames 74 - 77, closing it, come within
		// 8 m of earlier ones (frames 0 and 1), so nearly every tentative
		// loop is a false candidate that verification rejects, the
		// verifiers' worst case (with KITTI's rig none is accepted).
		settings.load(*openAppConfig(defaultConfigPath()));
		simulateKittiDrive(dir, 31, 160, 80, settings.reading, sweeps_alone, odometry);
		DriveReader(dir.file("d/drive.rawlog"), settings.reading).read([&](SensorFrame& f) { frames.push_back(f); });
		models = loadModel(defaultModelPath(), settings.vdlsd, settings.sift, settings.quantisation);
	}
};

const KittiSizeDrive& drive()
{
	static const KittiSizeDrive d;
	return d;
}

/** `local_maps` false: each sweep described alone (the default model was
 * trained on local maps, so only the time means anything there). */
void runDetector(benchmark::State& state, bool parallel, bool local_maps = true)
{
	const auto& d = drive();
	const auto& frames = local_maps ? d.frames : d.sweeps_alone;
	LoopDetectionOptions o = d.settings.loops;
	o.parallel_streams = parallel;
	size_t loops = 0;
	// Mean milliseconds a frame of each stream's stages, to show where the time goes.
	std::map<std::string, double> stage_ms;
	for (auto _ : state)
	{
		LoopDetector detector(d.models, d.settings.fabmap, d.settings.verification, o);
		loops = 0;
		stage_ms.clear();
		for (const auto& f : frames)
		{
			const FrameResult r = detector.process(f);
			loops += r.fused ? 1 : 0;
			for (const auto& s : r.streams)
			{
				stage_ms[s.stream + "_features_ms"] += s.features_ms / double(d.frames.size());
				stage_ms[s.stream + "_fabmap_ms"] += s.fabmap_ms / double(d.frames.size());
				stage_ms[s.stream + "_verify_ms"] += s.verification_ms / double(d.frames.size());
				stage_ms[s.stream + "_scan_ms"] += s.scan_ms / double(d.frames.size());
			}
		}
	}
	for (const auto& [name, ms] : stage_ms) state.counters[name] = ms;
	state.counters["frames_per_s"] =
		benchmark::Counter(double(d.frames.size()), benchmark::Counter::kIsIterationInvariantRate);
	state.counters["loops"] = double(loops);
	state.counters["points"] = double(d.frames.front().lidar->size());
}
}  // namespace

static void BM_LoopDetectorKittiSizeParallelStreams(benchmark::State& state) { runDetector(state, true); }
BENCHMARK(BM_LoopDetectorKittiSizeParallelStreams)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

static void BM_LoopDetectorKittiSizeOneThreadPerFrame(benchmark::State& state) { runDetector(state, false); }
BENCHMARK(BM_LoopDetectorKittiSizeOneThreadPerFrame)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

/** The baseline of the local maps, in the same run: every sweep alone. */
static void BM_LoopDetectorKittiSizeParallelStreamsSweepsAlone(benchmark::State& state)
{
	runDetector(state, true, false);
}
BENCHMARK(BM_LoopDetectorKittiSizeParallelStreamsSweepsAlone)
	->Unit(benchmark::kMillisecond)
	->Iterations(1)
	->UseRealTime();

/** Building the sweeps' local maps ([lidar_reading] local_map_*): the
 * neighbours' ICP and placement, per frame. */
static void BM_LocalMapKittiSize(benchmark::State& state)
{
	const auto& d = drive();
	size_t points = 0;
	for (auto _ : state)
	{
		NeighbourSweeps sweeps(d.settings.reading.lidar);
		points = 0;
		auto sink = [&](SensorFrame& f) { points += f.lidar ? f.lidar->neighbour_points_sensor.size() : 0; };
		for (const auto& f : d.sweeps_alone) sweeps.push(f, d.odometry, sink);
		sweeps.flush(d.odometry, sink);
	}
	state.counters["ms_per_frame"] = benchmark::Counter(
		double(d.sweeps_alone.size()) * 1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
	state.counters["neighbour_points_per_frame"] = double(points) / double(d.sweeps_alone.size());
}
BENCHMARK(BM_LocalMapKittiSize)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

/** Each stream's features of one frame alone (the parts of the rate). */
static void BM_StreamFeaturesKittiSize(benchmark::State& state)
{
	const auto& d = drive();
	const std::string stream = state.range(0) == 0 ? "video" : "lidar";
	const auto features = makeStreamFeatures(stream, d.settings.vdlsd, d.settings.sift);
	size_t k = 0, n = 0;
	for (auto _ : state) n = features->extract(d.frames[k++ % d.frames.size()])->descriptors.rows();
	state.SetLabel(stream);
	state.counters["features"] = double(n);
}
BENCHMARK(BM_StreamFeaturesKittiSize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

namespace
{
/** The real job at KITTI size: seed 33's first 140 frames of the KITTI
 * profile (430 m at 10 m/s, frames at 2 Hz), 46 of them (33%) revisits
 * (the evaluator's: an earlier frame within 8 m, 30 s or more before), so
 * verification, scan refinement and the online graph run at the share a
 * drive with loops gives them. Each sweep goes through what placerec-detect
 * does with it: its local map (NeighbourSweeps: the neighbours' ICP) and the
 * loop closer (both streams' features, FAB-MAP, verification, scan
 * refinement, fusion, the online pose graph and its optimisations). */
struct RevisitDrive
{
	static constexpr size_t kFrames = 140;
	test::TempDir dir;
	std::vector<SensorFrame> sweeps;
	Trajectory odometry;
	LoopDetectorSettings settings;
	PoseGraphOptions graph;
	std::vector<StreamModel> models;
	size_t revisits = 0;

	RevisitDrive()
	{
		const auto config = openAppConfig(defaultConfigPath());
		settings.load(*config);
		graph.load(*config);
		simulateKittiDrive(dir, 33, 500, kFrames, settings.reading, sweeps, odometry);
		models = loadModel(defaultModelPath(), settings.vdlsd, settings.sift, settings.quantisation);
		// Revisits as the evaluator counts them: an earlier frame within
		// true_distance_m, exclusion_window_s or more before.
		const EvaluationOptions rule;
		const Trajectory truth = readTumTrajectory(dir.file("d/ground_truth.txt"));
		std::vector<std::pair<double, Eigen::Vector3d>> at;
		for (const auto& f : sweeps)
			if (const auto p = truth.poseNear(f.timestamp_s, 0.05)) at.emplace_back(f.timestamp_s, Eigen::Vector3d(p->x, p->y, p->z));
		for (size_t i = 0; i < at.size(); i++)
			for (size_t j = 0; j < i; j++)
				if (at[j].first <= at[i].first - rule.exclusion_window_s &&
					(at[j].second - at[i].second).norm() <= rule.true_distance_m)
				{
					revisits++;
					break;
				}
	}
};

const RevisitDrive& revisitDrive()
{
	static const RevisitDrive d;
	return d;
}

/** User and system CPU time of the whole process so far (every thread). */
double processCpuMs()
{
	rusage u{};
	getrusage(RUSAGE_SELF, &u);
	auto ms = [](const timeval& t) { return 1e3 * double(t.tv_sec) + 1e-3 * double(t.tv_usec); };
	return ms(u.ru_utime) + ms(u.ru_stime);
}

/** The mean and the 95th percentile of a stage's milliseconds a frame. */
void reportStage(benchmark::State& state, const std::string& name, std::vector<double> ms)
{
	if (ms.empty()) return;
	double sum = 0;
	for (double v : ms) sum += v;
	std::sort(ms.begin(), ms.end());
	const size_t k = std::min(ms.size() - 1, size_t(std::ceil(0.95 * double(ms.size()))) - 1);
	state.counters[name + "_mean_ms"] = sum / double(ms.size());
	state.counters[name + "_p95_ms"] = ms[k];
}
}  // namespace

/** Frames per second of the whole job, and each stage's mean and 95th
 * percentile (a stream's stages run on its own thread, beside the other's:
 * they do not add up to the frame). */
static void BM_RealJobKittiSizeWithRevisits(benchmark::State& state)
{
	const auto& d = revisitDrive();
	std::map<std::string, std::vector<double>> stages;
	size_t loops = 0, optimisations = 0;
	double cpu_ms = 0;
	for (auto _ : state)
	{
		stages.clear();
		const double cpu0 = processCpuMs();
		NeighbourSweeps local_maps(d.settings.reading.lidar);
		DriveLoopCloser closer(
			std::make_unique<LoopDetector>(d.models, d.settings.fabmap, d.settings.verification, d.settings.loops),
			d.settings.verification, d.graph);
		double closer_ms_this_push = 0;
		const NeighbourSweeps::Sink close = [&](SensorFrame& f) {
			const auto t0 = std::chrono::steady_clock::now();
			const ClosedFrame c = closer.process(f, d.odometry);
			const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
			closer_ms_this_push += ms;
			stages["loop_closer"].push_back(ms);
			if (!c.detection) return;
			for (const auto& s : c.detection->streams)
			{
				stages[s.stream + "_features"].push_back(s.features_ms);
				stages[s.stream + "_fabmap"].push_back(s.fabmap_ms);
				stages[s.stream + "_verify"].push_back(s.verification_ms);
				stages[s.stream + "_scan"].push_back(s.scan_ms);
			}
		};
		auto timed = [&](auto&& step) {
			closer_ms_this_push = 0;
			const auto t0 = std::chrono::steady_clock::now();
			step();
			const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
			stages["frame"].push_back(ms);
			stages["local_map"].push_back(ms - closer_ms_this_push);
		};
		for (const auto& f : d.sweeps) timed([&] { local_maps.push(f, d.odometry, close); });
		timed([&] { local_maps.flush(d.odometry, close); });
		loops = closer.loops().size();
		optimisations = closer.onlineOptimisations();
		cpu_ms = processCpuMs() - cpu0;
	}
	// The flush hands on the last frame (the local map's lag): its time is
	// the frame's, and the first push's the local map's alone.
	for (const auto& [name, ms] : stages) reportStage(state, name, ms);
	state.counters["frames_per_s"] =
		benchmark::Counter(double(d.sweeps.size()), benchmark::Counter::kIsIterationInvariantRate);
	state.counters["frames"] = double(d.sweeps.size());
	// CPU time a frame over both cores: what the rate could reach if the
	// cores never waited (cpu_ms_per_frame / 2 ms a frame).
	state.counters["cpu_ms_per_frame"] = cpu_ms / double(d.sweeps.size());
	state.counters["revisits"] = double(d.revisits);
	state.counters["loops"] = double(loops);
	state.counters["optimisations"] = double(optimisations);
}
BENCHMARK(BM_RealJobKittiSizeWithRevisits)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

BENCHMARK_MAIN();
