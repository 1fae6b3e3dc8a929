/* Multi-sensor place recognition (placerec). */
// Feature extraction at KITTI size, one thread: VD-LSD on a full HDL-64E
// scan (121,618 points), including voxel thinning, neighbourhoods and every
// local shape.
#include <benchmark/benchmark.h>
#include <placerec/bow/Vocabulary.h>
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


// Quantisation of a frame's 2,000 SIFT descriptors (128-D) against a
// 10,000-word vocabulary: exact, by matrix products.
static void BM_Quantise2000SiftTo10kWords(benchmark::State& state)
{
	const DescriptorMatrix words = DescriptorMatrix::Random(10000, 128);
	const DescriptorMatrix frame = DescriptorMatrix::Random(2000, 128);
	const Vocabulary vocab(words, "sift");
	for (auto _ : state) benchmark::DoNotOptimize(vocab.quantise(frame));
}
BENCHMARK(BM_Quantise2000SiftTo10kWords)->Unit(benchmark::kMillisecond);

// k-means: 100,000 VD-LSD-sized descriptors (64-D) into 1,000 words, ten
// Lloyd iterations (the 1,000,000 x 10,000 case scales as N x k).
static void BM_KMeans100kTo1kWords10Iterations(benchmark::State& state)
{
	const DescriptorMatrix data = DescriptorMatrix::Random(100000, 64);
	for (auto _ : state) benchmark::DoNotOptimize(kMeans(data, 1000, 10, 0.0, 1));
}
BENCHMARK(BM_KMeans100kTo1kWords10Iterations)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
