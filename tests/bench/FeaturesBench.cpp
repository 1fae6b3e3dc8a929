/* Multi-sensor place recognition (placerec). */
// Feature extraction at KITTI size, one thread: VD-LSD on a full HDL-64E
// scan (121,618 points), including voxel thinning, neighbourhoods and every
// local shape.
#include <benchmark/benchmark.h>
#include <placerec/bow/Vocabulary.h>
#include <placerec/bow/VocabularyTree.h>
#include <placerec/features/SiftExtractor.h>
#include <placerec/features/StereoMatcher.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/io/KittiFiles.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "TestData.h"
#include "bow/NearestCentre.h"
#include "verify/DescriptorDistances.h"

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

// The same by each nearest-centre kernel: 1 portable (Eigen), 2 AVX2,
// 3 AVX-512 (skipped where the CPU lacks it).
static void BM_Quantise2000SiftTo10kWordsByKernel(benchmark::State& state)
{
	const auto kernel = detail::NearestKernel(state.range(0));
	if (!detail::kernelAvailable(kernel))
	{
		state.SkipWithError("this CPU does not run that kernel");
		return;
	}
	const DescriptorMatrix words = DescriptorMatrix::Random(10000, 128);
	const DescriptorMatrix frame = DescriptorMatrix::Random(2000, 128);
	const Eigen::VectorXf norms = words.rowwise().squaredNorm();
	const auto packed = detail::packCentres(words);
	std::vector<uint32_t> out;
	for (auto _ : state) detail::nearestCentres(frame, words, norms, packed, out, nullptr, kernel);
}
BENCHMARK(BM_Quantise2000SiftTo10kWordsByKernel)->ArgName("kernel")->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

// The distance matrix of verification's descriptor matching, two lidar
// frames of 1,200 salient points each: range(0) the kernel (1 portable, 2
// AVX2, 3 AVX-512), range(1) the descriptor's length (VD-LSD's words' 64,
// its verification descriptor's 243). One thread, as a stream verifies.
static void BM_DescriptorDistances1200x1200ByKernel(benchmark::State& state)
{
	const auto kernel = detail::NearestKernel(state.range(0));
	if (!detail::kernelAvailable(kernel))
	{
		state.SkipWithError("this CPU does not run that kernel");
		return;
	}
	const int dim = int(state.range(1));
	const DescriptorMatrix q = DescriptorMatrix::Random(1200, dim).cwiseAbs();
	const DescriptorMatrix m = DescriptorMatrix::Random(1200, dim).cwiseAbs();
	detail::DistanceRows d;
	const int threads = Eigen::nbThreads();
	Eigen::setNbThreads(1);
	for (auto _ : state)
	{
		detail::squaredDistances(q, m, d, kernel);
		benchmark::DoNotOptimize(d.row(0));
	}
	Eigen::setNbThreads(threads);
}
BENCHMARK(BM_DescriptorDistances1200x1200ByKernel)
	->ArgNames({"kernel", "dim"})
	->ArgsProduct({{1, 2, 3}, {64, 243}})
	->Unit(benchmark::kMillisecond);

// The same with the vocabulary tree, searching 1 to 8 leaves (approximate;
// its agreement with the exact word is measured by VocabularyTree_unittest
// on real SIFT).
static void BM_Quantise2000SiftTo10kWordsTree(benchmark::State& state)
{
	const DescriptorMatrix words = DescriptorMatrix::Random(10000, 128);
	const DescriptorMatrix frame = DescriptorMatrix::Random(2000, 128);
	const Vocabulary vocab(words, "sift");
	const VocabularyTree tree(vocab, 16, 48, int(state.range(0)));
	for (auto _ : state) benchmark::DoNotOptimize(tree.quantise(frame));
	state.counters["tree_nodes"] = double(tree.nodes());
}
BENCHMARK(BM_Quantise2000SiftTo10kWordsTree)->ArgName("leaves")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// k-means: 100,000 VD-LSD-sized descriptors (64-D) into 1,000 words, ten
// Lloyd iterations (the 1,000,000 x 10,000 case scales as N x k).
static void BM_KMeans100kTo1kWords10Iterations(benchmark::State& state)
{
	const DescriptorMatrix data = DescriptorMatrix::Random(100000, 64);
	for (auto _ : state) benchmark::DoNotOptimize(kMeans(data, 1000, 10, 0.0, 1));
}
BENCHMARK(BM_KMeans100kTo1kWords10Iterations)->Unit(benchmark::kSecond)->Iterations(1);

// The target case: 1,000,000 SIFT-length descriptors (128-D) into
// 10,000 words, ten Lloyd iterations (tolerance 0: none stops early), a few
// minutes on two cores. Uniform data: every iteration moves points.
static void BM_KMeans1MTo10kWords128D10Iterations(benchmark::State& state)
{
	const DescriptorMatrix data = DescriptorMatrix::Random(1000000, 128);
	for (auto _ : state) benchmark::DoNotOptimize(kMeans(data, 10000, 10, 0.0, 1));
}
BENCHMARK(BM_KMeans1MTo10kWords128D10Iterations)->Unit(benchmark::kSecond)->Iterations(1);

namespace
{
/** A KITTI-size (1241 x 376) grey image cut from a real photograph, and a
 * right image with a 20 px disparity. */
std::pair<cv::Mat, cv::Mat> kittiSizePair()
{
	cv::Mat img = cv::imread(test::mrptDataset("stereo-calib/0_left.jpg"), cv::IMREAD_GRAYSCALE), big;
	cv::resize(img, big, cv::Size(1241, 931));
	const cv::Mat left = big(cv::Rect(0, 280, 1241, 376)).clone();
	cv::Mat right;
	const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -20.0, 0, 1, 0);
	cv::warpAffine(left, right, shift, left.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
	return {left, right};
}
}  // namespace

static void BM_SiftKittiImage(benchmark::State& state)
{
	const auto [left, right] = kittiSizePair();
	const SiftExtractor x{SiftOptions{}};
	size_t n = 0;
	for (auto _ : state) n = x.extract(left).size();
	state.counters["features"] = double(n);
}
BENCHMARK(BM_SiftKittiImage)->Unit(benchmark::kMillisecond);

// Argument: 1 mutual matches (the default), 0 one way (before 2026-12-24).
static void BM_StereoCorrespondenceKitti(benchmark::State& state)
{
	const auto [left, right] = kittiSizePair();
	SiftOptions o;
	o.stereo_mutual = state.range(0) != 0;
	const SiftExtractor x(o);
	const auto lf = x.extract(left), rf = x.extract(right);
	StereoPair pair;
	pair.fx = pair.fy = 718.856;
	pair.cx = 607.19;
	pair.cy = 185.22;
	pair.baseline_m = 0.537;
	size_t n = 0;
	for (auto _ : state) n = matchStereo(pair, lf, rf, o).size();
	state.counters["matches"] = double(n);
}
BENCHMARK(BM_StereoCorrespondenceKitti)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
