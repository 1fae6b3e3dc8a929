/* Multi-sensor place recognition (placerec). */
// FAB-MAP at scale, one core: Chow-Liu training for a 10,000-word
// vocabulary, and FAB-MAP 2.0 queries against maps of 1,000 to 100,000
// places, with index memory per place and the filter's calibration at that
// size: the mean new-place probability of scenes not in the map, and for
// revisits how often the best candidate is the right place and its mean
// posterior. Synthetic appearance vectors with Zipf-distributed words, ~300
// words a frame (SyntheticAppearance.h).
#include <benchmark/benchmark.h>
#include <placerec/fabmap/FabMap.h>
#include <placerec/fabmap/NewPlaceLikelihood.h>

#include <map>
#include <random>

#include "SyntheticAppearance.h"

using namespace placerec;

namespace
{
constexpr uint32_t kWords = 10000;
constexpr uint32_t kElementsPerPlace = 350;	 // ~300 words detected a frame

std::vector<WordIds> trainingFrames(size_t n)
{
	test::SyntheticScenes scenes(kWords, kElementsPerPlace, 42);
	scenes.useZipfWords();
	std::vector<WordIds> frames;
	for (size_t i = 0; i < n; i++) frames.push_back(scenes.observe(scenes.makePlace()));
	return frames;
}

const std::shared_ptr<const FabMapModel>& model()
{
	static const auto m = std::make_shared<const FabMapModel>(learnFabMapModel(trainingFrames(3000), kWords, 1.0, 1000));
	return m;
}

struct Map
{
	std::unique_ptr<FabMap> fabmap;
	std::vector<WordIds> places;
	test::SyntheticScenes scenes{kWords, kElementsPerPlace, 7};
};

Map& mapOf(uint32_t places, NewPlaceModel new_place_model)
{
	static std::map<std::pair<uint32_t, NewPlaceModel>, std::unique_ptr<Map>> maps;
	auto& m = maps[{places, new_place_model}];
	if (!m)
	{
		m = std::make_unique<Map>();
		m->scenes.useZipfWords();
		FabMapOptions options;
		options.new_place_model = new_place_model;
		m->fabmap = std::make_unique<FabMap>(model(), options, FabMapVariant::InvertedIndex2);
		for (uint32_t p = 0; p < places; p++)
		{
			m->places.push_back(m->scenes.makePlace());
			m->fabmap->addPlace(m->scenes.observe(m->places.back()));
		}
	}
	return *m;
}
}  // namespace

static void BM_ChowLiuTraining_10kWords_3kFrames(benchmark::State& state)
{
	const auto frames = trainingFrames(3000);
	size_t words = 0;
	for (const auto& f : frames) words += f.size();
	for (auto _ : state) benchmark::DoNotOptimize(learnChowLiuTree(frames, kWords, 1.0));
	state.counters["words_per_frame"] = double(words) / frames.size();
}
BENCHMARK(BM_ChowLiuTraining_10kWords_3kFrames)->Unit(benchmark::kSecond)->Iterations(1);

/** Calibration counters, from queries outside the timing. */
void reportCalibration(benchmark::State& state, Map& m)
{
	constexpr int kQueries = 200;
	double new_place = 0, revisit_top1 = 0, revisit_posterior = 0;
	for (int i = 0; i < kQueries; i++)
	{
		new_place += m.fabmap->query(m.scenes.observe(m.scenes.makePlace())).new_place_probability;
		const uint32_t place = uint32_t((i * 104729u) % m.places.size());
		const FabMapQuery q = m.fabmap->query(m.scenes.observe(m.places[place]));
		if (!q.candidates.empty() && q.candidates.front().place == place)
		{
			revisit_top1 += 1;
			revisit_posterior += q.candidates.front().probability;
		}
	}
	state.counters["unseen_new_place_p"] = new_place / kQueries;
	state.counters["revisit_top1"] = revisit_top1 / kQueries;
	state.counters["revisit_top1_posterior"] = revisit_top1 > 0 ? revisit_posterior / revisit_top1 : 0.0;
}

/** Arguments: places in the map, NewPlaceModel. */
static void BM_FabMap2Query(benchmark::State& state)
{
	Map& m = mapOf(uint32_t(state.range(0)), NewPlaceModel(state.range(1)));
	// Revisits of random places of the map, prepared outside the timing.
	std::vector<WordIds> queries;
	for (int i = 0; i < 64; i++) queries.push_back(m.scenes.observe(m.places[(i * 7919) % m.places.size()]));
	size_t i = 0;
	for (auto _ : state) benchmark::DoNotOptimize(m.fabmap->query(queries[i++ % queries.size()]));
	state.counters["places"] = double(m.fabmap->places());
	state.counters["index_bytes_per_place"] = double(m.fabmap->indexMemoryBytes()) / m.fabmap->places();
	reportCalibration(state, m);
}
BENCHMARK(BM_FabMap2Query)
	->ArgNames({"places", "new_place_model"})
	->ArgsProduct({{1000, 10000, 100000},
				   {int64_t(NewPlaceModel::SampledTail), int64_t(NewPlaceModel::SampledLogNormal),
					int64_t(NewPlaceModel::SampledMean)}})
	->Unit(benchmark::kMillisecond);

/** The new-place estimate alone, from 1,000 samples' log-likelihoods (the
 * part of a query that does not depend on the map); argument: NewPlaceModel. */
static void BM_NewPlaceEstimate_1kSamples(benchmark::State& state)
{
	std::mt19937_64 rng(11);
	std::normal_distribution<double> body(-1100.0, 8.0);
	std::vector<double> ll(1000);
	for (double& x : ll) x = body(rng);
	const auto model = NewPlaceModel(state.range(0));
	for (auto _ : state)
	{
		switch (model)
		{
			case NewPlaceModel::SampledTail: benchmark::DoNotOptimize(sampledTailLogLikelihood(ll, 10000, 2.0)); break;
			case NewPlaceModel::SampledLogNormal: benchmark::DoNotOptimize(sampledLogNormalLogLikelihood(ll)); break;
			default: benchmark::DoNotOptimize(sampledMeanLogLikelihood(ll));
		}
	}
}
BENCHMARK(BM_NewPlaceEstimate_1kSamples)
	->ArgName("new_place_model")
	->Arg(int64_t(NewPlaceModel::SampledTail))
	->Arg(int64_t(NewPlaceModel::SampledLogNormal))
	->Arg(int64_t(NewPlaceModel::SampledMean))
	->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
