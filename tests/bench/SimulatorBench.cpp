/* Multi-sensor place recognition (placerec). */
// Drive generation speed at the simulator's defaults: 640x480 stereo and an
// HDL-64E at 0.2 degrees (115,200 beams a sweep), on every core.
#include <benchmark/benchmark.h>
#include <placerec/sim/DriveSimulator.h>
#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/StereoRenderer.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>

#include "TestData.h"

using namespace placerec;
using namespace placerec::sim;

namespace
{
const World& urban()
{
	static const World w = generateWorld({Profile::Urban, 1, 3000});
	return w;
}
}  // namespace

static void BM_LidarSweepHdl64eUrban(benchmark::State& state)
{
	const World& w = urban();
	const Route route(w, 8.0);
	const LidarSimulator lidar(w, LidarSimOptions{});
	size_t k = 0, returns = 0;
	for (auto _ : state)
	{
		const auto sweep = lidar.sweep(route.poseAt(double(k++ % 300)), k);
		returns = size_t(std::count_if(sweep.image.range.begin(), sweep.image.range.end(), [](uint16_t r) { return r; }));
	}
	state.counters["beams"] = double(lidar.beams().beams() * lidar.columns());
	state.counters["returns"] = double(returns);
}
BENCHMARK(BM_LidarSweepHdl64eUrban)->Unit(benchmark::kMillisecond);

static void BM_StereoPair640x480Urban(benchmark::State& state)
{
	const World& w = urban();
	const Route route(w, 8.0);
	StereoRenderer renderer(w, daylightAt(12), StereoRigOptions{});
	cv::Mat warm_left, warm_right;	// the first frame uploads the textures
	renderer.render(route.poseAt(0), 0, warm_left, warm_right);
	size_t k = 0;
	for (auto _ : state)
	{
		cv::Mat left, right;
		renderer.render(route.poseAt(double(k++ % 300)), k, left, right);
		benchmark::DoNotOptimize(left.data);
	}
}
BENCHMARK(BM_StereoPair640x480Urban)->Unit(benchmark::kMillisecond);

// The whole tool, per profile: world, scene, then 40 frames written (PNG
// pairs, rawlog, ground truth, world.json, world.png). frames_per_second
// counts the frames only, setup_s is the world and scene set-up. `kitti`
// is `--profile kitti`: the urban world, KITTI's rig.
static void BM_SimulateDrive40Frames(benchmark::State& state, Profile profile, SensorRig rig)
{
	test::TempDir tmp;
	DriveOptions o;
	useSensorRig(o, rig);
	o.profile = profile;
	o.seed = 1;
	o.out_dir = tmp.path();
	double setup = 0;
	for (auto _ : state)
	{
		o.max_frames = 1;
		const auto t0 = std::chrono::steady_clock::now();
		simulateDrives(o);
		const auto t1 = std::chrono::steady_clock::now();
		o.max_frames = 41;
		simulateDrives(o);
		const auto t2 = std::chrono::steady_clock::now();
		const double one = std::chrono::duration<double>(t1 - t0).count();
		const double many = std::chrono::duration<double>(t2 - t1).count();
		setup = one;
		state.SetIterationTime(many);
		state.counters["frames_per_second"] = 40.0 / (many - one);
	}
	state.counters["setup_s"] = setup;
}
BENCHMARK_CAPTURE(BM_SimulateDrive40Frames, urban, Profile::Urban, SensorRig::Reference)
	->UseManualTime()
	->Iterations(2)
	->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SimulateDrive40Frames, rural, Profile::Rural, SensorRig::Reference)
	->UseManualTime()
	->Iterations(2)
	->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_SimulateDrive40Frames, kitti, Profile::Urban, SensorRig::Kitti)
	->UseManualTime()
	->Iterations(2)
	->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
