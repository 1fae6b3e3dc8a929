/* Multi-sensor place recognition (placerec). */
// The main job's rate at KITTI size: an HDL-64E sweep at 0.2 degrees and a
// 1241x376 stereo pair a frame, through the loop detector with the default
// model (both streams in parallel, FAB-MAP, verification, scan refinement),
// on every core. The frames are simulated once and held in memory, so the
// rate excludes reading the rawlog.
#include <benchmark/benchmark.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/DriveReader.h>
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
	LoopDetectorSettings settings;
	std::vector<StreamModel> models;

	KittiSizeDrive()
	{
		// 80 frames, about 5 m apart (slower in corners): seed 31's first
		// block loop (272 m). Only frames 74 - 77, closing it, come within
		// 8 m of earlier ones (frames 0 and 1), so nearly every tentative
		// loop is a false candidate that verification rejects, the
		// verifiers' worst case.
		std::string out;
		const std::string cmd = test::binPath("placerec-rawlog") +
								" simulate --profile urban --seed 31 --length 160 --rate 2 --speed 10"
								" --max-frames 80 --image-size 1241x376 --out " +
								dir.file("d");
		if (test::runCommand(cmd, out) != 0) throw std::runtime_error("simulation failed: " + out);
		settings.load(*openAppConfig(defaultConfigPath()));
		DriveReader(dir.file("d/drive.rawlog"), settings.reading).read([&](SensorFrame& f) { frames.push_back(f); });
		models = loadModel(defaultModelPath(), settings.vdlsd, settings.sift, settings.quantisation);
	}
};

const KittiSizeDrive& drive()
{
	static const KittiSizeDrive d;
	return d;
}

void runDetector(benchmark::State& state, bool parallel)
{
	const auto& d = drive();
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
		for (const auto& f : d.frames)
		{
			const FrameResult r = detector.process(f);
			loops += r.fused ? 1 : 0;
			for (const auto& s : r.streams)
			{
				stage_ms[s.stream + "_features_ms"] += s.features_ms / double(d.frames.size());
				stage_ms[s.stream + "_fabmap_ms"] += s.fabmap_ms / double(d.frames.size());
				stage_ms[s.stream + "_verify_ms"] += s.verification_ms / double(d.frames.size());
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
