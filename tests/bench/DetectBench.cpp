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
#include <placerec/io/DriveReader.h>
#include <placerec/io/NeighbourSweeps.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/pipeline/ModelFiles.h>

#include <iostream>
#include <map>

#include "DetectApp.h"
#include "TestData.h"

using namespace placerec;

namespace
{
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
		std::string out;
		const std::string cmd = test::binPath("placerec-rawlog") +
								" simulate --profile kitti --seed 31 --length 160 --rate 2 --speed 10"
								" --max-frames 80 --out " +
								dir.file("d");
		if (test::runCommand(cmd, out) != 0) throw std::runtime_error("simulation failed: " + out);
		settings.load(*openAppConfig(defaultConfigPath()));
		DriveReader(dir.file("d/drive.rawlog"), settings.reading).read([&](SensorFrame& f) { frames.push_back(f); });
		DriveReaderOptions alone = settings.reading;
		alone.lidar.local_map_sweeps = 0;
		DriveReader reader(dir.file("d/drive.rawlog"), alone);
		reader.read([&](SensorFrame& f) { sweeps_alone.push_back(f); });
		odometry = reader.odometry();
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

BENCHMARK_MAIN();
