/* Multi-sensor place recognition (placerec). */
// Feature extraction at KITTI size, one thread: VD-LSD on a full HDL-64E
// scan (121,618 points), including voxel thinning, neighbourhoods and every
// local shape.
#include <benchmark/benchmark.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/io/KittiFiles.h>

#include "TestData.h"

using namespace placerec;

static void BM_VdLsdKittiScan(benchmark::State& state)
{
	const auto scan = readKittiBin(test::dataPath("kitti00/velodyne/000094.bin")).points_sensor;
	const VdLsdExtractor x{VdLsdOptions{}};
	size_t features = 0;
	for (auto _ : state)
	{
		const auto f = x.extract(scan);
		features = f.size();
		benchmark::DoNotOptimize(f.descriptors.data());
	}
	state.counters["points"] = double(scan.size());
	state.counters["salient_points"] = double(features);
}
BENCHMARK(BM_VdLsdKittiScan)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
