/* Multi-sensor place recognition (placerec). */
// placerec-viewer on a run of 20,000 frames (a 100 km drive, a frame every
// 5 m, one in ten closing a loop): drawing the top view, which the window
// redraws on every zoom, pan and selection; and loading the run.
#include <benchmark/benchmark.h>
#include <placerec/eval/RunFolder.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "TestData.h"
#include "ViewerModel.h"

using namespace placerec;

namespace
{
struct LargeRun
{
	test::TempDir dir;
	static constexpr int kFrames = 20000;
	LargeRun()
	{
		std::ofstream frames(dir.file("frames.csv")), loops(dir.file("loops.csv")), tum(dir.file("trajectory_optimized.txt"));
		frames << "frame,timestamp_s,lidar_points,lidar_model,stereo_image,odom_x,odom_y,odom_z,gt_x,gt_y,gt_z\n";
		loops << kLoopsCsvHeader << "\n";
		char line[256];
		for (int f = 0; f < kFrames; f++)
		{
			// Ten laps of a 10 km loop: later laps revisit the first one.
			const double a = 2 * M_PI * (f % 2000) / 2000.0, r = 1600 + 3.0 * (f / 2000);
			std::snprintf(line, sizeof line, "%d,%.6f,1000,HDL-64E,1,,,,,,\n", f, 0.5 * f);
			frames << line;
			std::snprintf(line, sizeof line, "%.6f %.3f %.3f 0 0 0 0 1\n", 0.5 * f, r * std::cos(a), r * std::sin(a));
			tum << line;
			if (f >= 2000 && f % 10 == 0)
			{
				for (const char* stream : {"lidar", "fused"})
				{
					std::snprintf(line, sizeof line, "%d,%d,%.6f,%.6f,%s,0.999,30,%d,x,0,0,0,0,0,0,1,1,refined\n", f, f % 2000, 0.5 * f,
								  0.5 * (f % 2000), stream, f % 30 ? 1 : 0);
					loops << line;
				}
			}
		}
	}
};

const LargeRun& largeRun()
{
	static const LargeRun r;
	return r;
}
}  // namespace

static void BM_ViewerTopView20000Frames(benchmark::State& state)
{
	const ViewerModel m = ViewerModel::load(largeRun().dir.path());
	TopView v;
	v.width = v.height = 700;
	v.fit(m.positions());
	TopViewOptions o;
	o.optimised = true;
	o.selected_loop = 5;
	o.current_frame = 12345;
	cv::Mat img;
	for (auto _ : state) drawTopView(m, v, o, img);
	state.counters["frames"] = double(m.frames());
	state.counters["loops"] = double(m.loops("fused").size());
}
BENCHMARK(BM_ViewerTopView20000Frames)->Unit(benchmark::kMillisecond);

static void BM_ViewerLoads20000FrameRun(benchmark::State& state)
{
	for (auto _ : state) benchmark::DoNotOptimize(ViewerModel::load(largeRun().dir.path()).frames());
}
BENCHMARK(BM_ViewerLoads20000FrameRun)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
