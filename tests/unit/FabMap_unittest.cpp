/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/fabmap/FabMap.h>
#include <placerec/pipeline/LoopDetectionOptions.h>

#include <algorithm>
#include <iterator>

#include "SyntheticAppearance.h"

using namespace placerec;
using placerec::test::SyntheticScenes;

namespace
{
// About realistic sparsity: 40 of 2,000 words per place (2%).
constexpr uint32_t kV = 2000;

/** A model trained on observations of places the test routes never visit;
 * by default every training frame is a new-place sample (FAB-MAP's
 * sampling estimate of p(Z | new place) needs many). */
std::shared_ptr<FabMapModel> trainedModel(SyntheticScenes& scenes, size_t samples = 600)
{
	std::vector<WordIds> training;
	for (int p = 0; p < 300; p++)
	{
		const WordIds place = scenes.makePlace();
		for (int k = 0; k < 2; k++) training.push_back(scenes.observe(place));
	}
	return std::make_shared<FabMapModel>(learnFabMapModel(training, kV, 1.0, samples));
}

FabMapOptions optionsForTests()
{
	FabMapOptions o;
	o.exclude_recent_places = 0;
	return o;
}

// Frames like the FAB-MAP benchmark's (and real ones): Zipf-distributed
// words of a 10,000-word vocabulary, ~300 a frame.
constexpr uint32_t kZipfWords = 10000;
SyntheticScenes zipfScenes(uint64_t seed)
{
	SyntheticScenes scenes(kZipfWords, 350, seed);
	scenes.useZipfWords();
	return scenes;
}

std::vector<WordIds> observationsOfNewPlaces(SyntheticScenes& scenes, int n)
{
	std::vector<WordIds> frames;
	for (int p = 0; p < n; p++) frames.push_back(scenes.observe(scenes.makePlace()));
	return frames;
}
/** The inverted index's log-likelihoods of z, checked against the dense
 * oracle's. */
void expectTheOraclesLikelihoods(
	const PlaceLikelihoods& dense, const PlaceLikelihoods& index, const FabMapTerms& terms, const WordIds& z)
{
	const auto q = terms.prepare(z);
	std::vector<double> a, b;
	dense.logLikelihoods(q, a);
	index.logLikelihoods(q, b);
	ASSERT_EQ(a.size(), b.size());
	for (size_t j = 0; j < a.size(); j++) ASSERT_NEAR(a[j], b[j], 1e-6) << "place " << j;
}
}  // namespace

// FAB-MAP 2.0 must give FAB-MAP 1.0's numbers: the oracle check. Small
// blocks put most places in sealed blocks, with merges into them and into
// the open block.
TEST(FabMap, InvertedIndexEqualsDenseLikelihoodsIncludingMergedPlaces)
{
	for (uint32_t block_places : {1u, 7u, 4096u})
	{
		SCOPED_TRACE("block of " + std::to_string(block_places) + " places");
		SyntheticScenes scenes(kV, 30, 1);
		const auto model = trainedModel(scenes);
		const auto terms = std::make_shared<FabMapTerms>(model->tree, 0.39, 0.005);
		auto dense = makeDenseFabMap1(terms);
		auto index = makeInvertedIndexFabMap2(terms, block_places);
		std::vector<WordIds> places;
		for (int p = 0; p < 25; p++)
		{
			places.push_back(scenes.makePlace());
			const WordIds z = scenes.observe(places.back());
			EXPECT_EQ(dense->addPlace(z), index->addPlace(z));
		}
		for (uint32_t p : {3u, 3u, 7u, 20u, 24u})  // revisits merged, one place twice
		{
			const WordIds z = scenes.observe(places[p]);
			dense->mergeIntoPlace(p, z);
			index->mergeIntoPlace(p, z);
		}
		for (int k = 0; k < 20; k++)
		{
			const WordIds z = k % 2 ? scenes.observe(places[k]) : scenes.observe(scenes.makePlace());
			expectTheOraclesLikelihoods(*dense, *index, *terms, z);
		}
		if (block_places < 4096) continue;
		// Dense memory grows by a vocabulary's worth per place, the index by
		// the place's words.
		const size_t dense_before = dense->memoryBytes(), index_before = index->memoryBytes();
		for (int p = 0; p < 25; p++)
		{
			const WordIds z = scenes.observe(scenes.makePlace());
			dense->addPlace(z);
			index->addPlace(z);
		}
		EXPECT_LT((index->memoryBytes() - index_before) * 10, dense->memoryBytes() - dense_before);
	}
	SyntheticScenes scenes(kV, 30, 1);
	const auto terms = std::make_shared<FabMapTerms>(trainedModel(scenes)->tree, 0.39, 0.005);
	EXPECT_THROW(makeInvertedIndexFabMap2(terms, 0), std::invalid_argument);
	EXPECT_THROW(makeInvertedIndexFabMap2(terms, 40000), std::invalid_argument);
}

TEST(FabMap, BothVariantsGiveTheSamePosterior)
{
	SyntheticScenes scenes(kV, 30, 2);
	const auto model = trainedModel(scenes);
	for (const NewPlaceModel npm :
		 {NewPlaceModel::SampledMean, NewPlaceModel::SampledLogNormal, NewPlaceModel::SampledTail,
		  NewPlaceModel::MeanField})
	{
		FabMapOptions o = optionsForTests();
		o.new_place_model = npm;
		FabMap one(model, o, FabMapVariant::Dense1), two(model, o, FabMapVariant::InvertedIndex2);
		std::vector<WordIds> places;
		for (int p = 0; p < 15; p++)
		{
			places.push_back(scenes.makePlace());
			const WordIds z = scenes.observe(places.back());
			one.addPlace(z);
			two.addPlace(z);
		}
		for (int k = 0; k < 10; k++)
		{
			const WordIds z = scenes.observe(places[k]);
			const FabMapQuery a = one.query(z), b = two.query(z);
			EXPECT_NEAR(a.new_place_log_likelihood, b.new_place_log_likelihood, 1e-6) << int(npm);
			EXPECT_NEAR(a.new_place_probability, b.new_place_probability, 1e-9) << int(npm);
			ASSERT_EQ(a.candidates.size(), b.candidates.size());
			for (size_t i = 0; i < a.candidates.size(); i++)
			{
				EXPECT_EQ(a.candidates[i].place, b.candidates[i].place);
				EXPECT_NEAR(a.candidates[i].probability, b.candidates[i].probability, 1e-9);
			}
		}
	}
}

// With the sampled mean and with the map-size-aware model (SampledTail): a
// map of 40 places is far smaller than the model's samples, where the tail
// estimate is floored at the sampled mean.
TEST(FabMap, RevisitsAreConfidentAtTheRightPlaceAndNewPlacesAreNew)
{
	for (const NewPlaceModel npm : {NewPlaceModel::SampledMean, NewPlaceModel::SampledTail})
	{
		SCOPED_TRACE(npm == NewPlaceModel::SampledMean ? "sampled mean" : "sampled tail");
		FabMapOptions options;
		options.new_place_model = npm;
		SyntheticScenes scenes(kV, 40, 3);
		const auto model = trainedModel(scenes);
		FabMap fm(model, options, FabMapVariant::InvertedIndex2);
		std::vector<WordIds> route;
		for (int p = 0; p < 40; p++) route.push_back(scenes.makePlace());

		// First traversal: every frame is a new place. Chance overlaps of rare
		// words make single frames vary; the bulk must be clearly new.
		std::vector<double> p_new;
		for (const auto& place : route)
		{
			const FabMapStep s = fm.process(scenes.observe(place));
			EXPECT_EQ(s.update, PlaceUpdate::AddedNewPlace);
			EXPECT_FALSE(s.query.tentativeLoop(0.99)) << "no false loop in a first traversal";
			p_new.push_back(s.query.new_place_probability);
		}
		std::sort(p_new.begin(), p_new.end());
		EXPECT_GT(p_new[p_new.size() / 2], 0.9) << "median new-place probability";
		EXPECT_GT(p_new[p_new.size() / 10], 0.5) << "10th percentile";
		// Second traversal of the first 30 places: loops at the right place.
		for (uint32_t p = 0; p < 30; p++)
		{
			const FabMapQuery q = fm.query(scenes.observe(route[p]));
			const auto loop = q.tentativeLoop(0.99);
			ASSERT_TRUE(loop) << "place " << p << ": best " << q.candidates.front().probability;
			EXPECT_EQ(loop->place, p);
			EXPECT_LT(q.new_place_probability, 0.01);
		}
		// Places never seen are clearly new. FAB-MAP alone can still be fooled
		// by chance overlaps of rare words (the paper's reason for pose
		// verification): allow one tentative loop in twenty.
		std::vector<double> fresh;
		int false_loops = 0;
		for (int k = 0; k < 20; k++)
		{
			const FabMapQuery q = fm.query(scenes.observe(scenes.makePlace()));
			false_loops += q.tentativeLoop(0.99).has_value();
			fresh.push_back(q.new_place_probability);
		}
		std::sort(fresh.begin(), fresh.end());
		EXPECT_LE(false_loops, 1);
		EXPECT_GT(fresh[fresh.size() / 2], 0.9) << "median new-place probability of unseen places";
	}
}

// The sampled mean of p(Z | L) over S training places is ruled by its few
// largest terms; a map of N >> S places samples that tail better, so with it
// the new-place probability of unseen scenes falls as the map grows. The
// log-normal expectation does not depend on S: unseen scenes stay mostly new while
// revisits keep their place and their confidence. Its Gaussian fit needs
// log-likelihoods that are sums of many words' terms: Zipf-distributed
// words, ~300 a frame, as the FAB-MAP benchmark's (and real) frames.
TEST(FabMap, TheLogNormalNewPlaceModelStaysCalibratedAsTheMapOutgrowsItsSamples)
{
	SyntheticScenes scenes = zipfScenes(9);
	const std::vector<WordIds> training = observationsOfNewPlaces(scenes, 600);
	const auto model = std::make_shared<const FabMapModel>(learnFabMapModel(training, kZipfWords, 1.0, 50));
	std::vector<WordIds> places;
	for (int p = 0; p < 2000; p++) places.push_back(scenes.makePlace());
	std::vector<WordIds> map_frames, unseen, revisits;
	for (const auto& place : places) map_frames.push_back(scenes.observe(place));
	for (int k = 0; k < 40; k++) unseen.push_back(scenes.observe(scenes.makePlace()));
	for (int k = 0; k < 40; k++) revisits.push_back(scenes.observe(places[size_t(k) * 47]));
	double mean_new_place[2] = {0, 0};
	for (const NewPlaceModel npm : {NewPlaceModel::SampledMean, NewPlaceModel::SampledLogNormal})
	{
		FabMapOptions o = optionsForTests();
		o.new_place_model = npm;
		FabMap fm(model, o, FabMapVariant::InvertedIndex2);
		for (const auto& z : map_frames) fm.addPlace(z);
		double& mean = mean_new_place[npm == NewPlaceModel::SampledLogNormal];
		for (const auto& z : unseen) mean += fm.query(z).new_place_probability / double(unseen.size());
		if (npm != NewPlaceModel::SampledLogNormal) continue;
		for (size_t k = 0; k < revisits.size(); k++)
		{
			const auto loop = fm.query(revisits[k]).tentativeLoop(0.99);
			ASSERT_TRUE(loop) << "revisit " << k;
			EXPECT_EQ(loop->place, k * 47);
		}
	}
	// Measured: 0.81 log-normal, 0.06 sampled mean (40 places a sample; the
	// FAB-MAP benchmark's 100 places a sample: 0.86 and 0.09).
	EXPECT_GE(mean_new_place[1], 0.75) << "log-normal, 2,000 places, 50 samples";
	EXPECT_LE(mean_new_place[0], 0.2) << "the sampled mean lags";
}

// The map-size-aware estimate (SampledTail) from 200 samples, against maps
// of 200 and 4,000 places of the same world: unseen scenes stay new at both
// sizes while the sampled mean lets them drift towards revisits as the map
// outgrows its samples; revisits keep their place and their confidence.
TEST(FabMap, TheTailNewPlaceModelStaysCalibratedAtEveryMapSize)
{
	SyntheticScenes scenes = zipfScenes(10);
	const std::vector<WordIds> training = observationsOfNewPlaces(scenes, 600);
	// The new-place samples: observations of places the tree was not
	// trained on, like the map's. (Samples taken from the 600 training
	// frames score 2.5 nats lower on average against an unseen scene than
	// the map's places do: the tree has fitted their words.)
	FabMapModel learnt = learnFabMapModel(training, kZipfWords, 1.0, 1);
	learnt.new_place_samples = observationsOfNewPlaces(scenes, 200);
	const auto model = std::make_shared<const FabMapModel>(std::move(learnt));
	std::vector<WordIds> places;
	for (int p = 0; p < 4000; p++) places.push_back(scenes.makePlace());
	std::vector<WordIds> map_frames, unseen;
	for (const auto& place : places) map_frames.push_back(scenes.observe(place));
	for (int k = 0; k < 40; k++) unseen.push_back(scenes.observe(scenes.makePlace()));
	double tail_at[2] = {0, 0}, sampled_at[2] = {0, 0};	 // 200 and 4,000 places
	for (const uint32_t size : {200u, 4000u})
	{
		for (const NewPlaceModel npm : {NewPlaceModel::SampledMean, NewPlaceModel::SampledTail})
		{
			FabMapOptions o = optionsForTests();
			o.new_place_model = npm;
			FabMap fm(model, o, FabMapVariant::InvertedIndex2);
			for (uint32_t p = 0; p < size; p++) fm.addPlace(map_frames[p]);
			double& mean = (npm == NewPlaceModel::SampledTail ? tail_at : sampled_at)[size > 200];
			for (const auto& z : unseen) mean += fm.query(z).new_place_probability / double(unseen.size());
			if (npm != NewPlaceModel::SampledTail) continue;
			for (uint32_t k = 0; k < 40; k++)
			{
				const uint32_t place = k * (size / 40);
				const FabMapQuery q = fm.query(scenes.observe(places[place]));
				const auto loop = q.tentativeLoop(0.99);
				ASSERT_TRUE(loop) << size << " places, revisit of " << place;
				EXPECT_EQ(loop->place, place);
			}
		}
	}
	// Measured: tail 0.80 and 0.86, the sampled mean 0.69 and 0.31.
	EXPECT_GE(tail_at[0], 0.75) << "tail, 200 places";
	EXPECT_GE(tail_at[1], tail_at[0] - 0.05) << "the tail estimate does not fall as the map grows";
	EXPECT_LE(sampled_at[1], sampled_at[0] - 0.2) << "the sampled mean does";
	EXPECT_GE(tail_at[1], sampled_at[1] + 0.4);
}

TEST(FabMap, RecentPlacesAreNotCandidates)
{
	SyntheticScenes scenes(kV, 40, 4);
	const auto model = trainedModel(scenes);
	FabMapOptions o;
	o.exclude_recent_places = 3;
	FabMap fm(model, o, FabMapVariant::InvertedIndex2);
	std::vector<WordIds> route;
	for (int p = 0; p < 10; p++)
	{
		route.push_back(scenes.makePlace());
		fm.addPlace(scenes.observe(route.back()));
	}
	for (const auto& c : fm.query(scenes.observe(route[8])).candidates) EXPECT_LT(c.place, 7u);
	EXPECT_TRUE(fm.query(scenes.observe(route[5])).tentativeLoop(0.99));
}

// The loop detector draws its hypotheses from the candidates FAB-MAP
// reports: asking for more hypotheses than top_candidates must not leave the
// extra ones unverified without a word, in either stream, whatever its cap.
TEST(FabMap, TheDetectorsFabMapReportsEveryHypothesisItVerifies)
{
	SyntheticScenes scenes(kV, 40, 5);
	const auto model = trainedModel(scenes);
	LoopDetectionOptions loops;
	loops.max_hypotheses = 15;
	loops.video_max_hypotheses = 12;
	FabMapOptions o;
	o.top_candidates = 10;
	for (const auto& [stream, cap] : {std::pair{"lidar", 15}, std::pair{"video", 12}})
	{
		const FabMapOptions reporting = loops.reportingHypotheses(o, stream);
		EXPECT_EQ(reporting.top_candidates, cap) << stream;
		FabMap fm(model, reporting, FabMapVariant::InvertedIndex2);
		for (int p = 0; p < 30; p++) fm.addPlace(scenes.observe(scenes.makePlace()));
		const FabMapQuery q = fm.query(scenes.observe(scenes.makePlace()));
		EXPECT_EQ(q.candidates.size(), size_t(cap)) << stream;
		EXPECT_EQ(loops.hypothesisRule(0.0, stream).hypotheses(q).size(), size_t(cap)) << stream;
	}
	o.top_candidates = 20;
	EXPECT_EQ(loops.reportingHypotheses(o, "lidar").top_candidates, 20) << "more candidates reported than verified stay";
}

// A stream without a cap of its own verifies max_hypotheses.
TEST(FabMap, AStreamsOwnHypothesisCapOverridesTheCommonOne)
{
	LoopDetectionOptions loops;
	loops.max_hypotheses = 15;
	loops.video_max_hypotheses = 0;
	EXPECT_EQ(loops.maxHypotheses("video"), 15);
	EXPECT_EQ(loops.maxHypotheses("lidar"), 15);
	loops.video_max_hypotheses = 5;
	EXPECT_EQ(loops.maxHypotheses("video"), 5);
	EXPECT_EQ(loops.maxHypotheses("lidar"), 15);
	EXPECT_EQ(loops.hypothesisRule(0.5, "video").max_hypotheses, 5u);
	EXPECT_EQ(loops.hypothesisRule(0.5, "video").threshold, 0.5);
}

namespace
{
/** The best revisit probability of each place after a first traversal in
 * which every place was seen in three consecutive, nearly identical frames
 * (the vehicle waiting at a junction). */
std::vector<double> revisitProbabilities(const FabMapOptions& o, uint64_t seed, std::vector<PlaceUpdate>* updates = nullptr)
{
	SyntheticScenes scenes(kV, 40, seed);
	const auto model = trainedModel(scenes);
	FabMap fm(model, o, FabMapVariant::InvertedIndex2);
	std::vector<WordIds> route;
	for (int p = 0; p < 20; p++) route.push_back(scenes.makePlace());
	for (const auto& place : route)
		for (int k = 0; k < 3; k++)
		{
			const auto step = fm.process(scenes.observe(place, 0.97, 0.0005));
			if (updates) updates->push_back(step.update);
		}
	// Drive elsewhere, so the route's places are no longer recent.
	for (int p = 0; p < 10; p++) fm.process(scenes.observe(scenes.makePlace()));
	std::vector<double> best;
	for (const auto& place : route)
	{
		const auto q = fm.query(scenes.observe(place));
		best.push_back(q.candidates.empty() ? 0.0 : q.candidates.front().probability);
	}
	return best;
}
}  // namespace

TEST(FabMap, RepeatedFramesSplitTheProbabilityWithoutKeyframesOrMerging)
{
	FabMapOptions plain;
	plain.exclude_recent_places = 5;
	const auto best = revisitProbabilities(plain, 5);
	size_t confident = 0;
	for (double p : best) confident += p >= 0.99;
	EXPECT_LT(confident, best.size() / 2) << "three copies of each place share its probability";
}

TEST(FabMap, KeyframesKeepRevisitsConfident)
{
	FabMapOptions o;
	o.exclude_recent_places = 5;
	o.keyframe_max_similarity = 0.4;  // same-place frames overlap more than this
	std::vector<PlaceUpdate> updates;
	const auto best = revisitProbabilities(o, 5, &updates);
	for (size_t p = 0; p < best.size(); p++) EXPECT_GE(best[p], 0.99) << "place " << p;
	EXPECT_EQ(std::count(updates.begin(), updates.end(), PlaceUpdate::AddedNewPlace), 20);
}

TEST(FabMap, MergingKeepsRevisitsConfident)
{
	FabMapOptions o;
	o.exclude_recent_places = 0;
	o.merge_revisits = true;
	std::vector<PlaceUpdate> updates;
	const auto best = revisitProbabilities(o, 5, &updates);
	for (size_t p = 0; p < best.size(); p++) EXPECT_GE(best[p], 0.99) << "place " << p;
	EXPECT_EQ(std::count(updates.begin(), updates.end(), PlaceUpdate::MergedIntoPlace), 40);
}

TEST(FabMap, KeyframeDistanceRule)
{
	SyntheticScenes scenes(kV, 40, 6);
	FabMapOptions o;
	o.keyframe_min_distance_m = 2.0;
	FabMap fm(trainedModel(scenes), o, FabMapVariant::InvertedIndex2);
	EXPECT_EQ(fm.process(scenes.observe(scenes.makePlace()), 100.0).update, PlaceUpdate::AddedNewPlace);
	EXPECT_EQ(fm.process(scenes.observe(scenes.makePlace()), 0.5).update, PlaceUpdate::SkippedAsRepeat);
	EXPECT_EQ(fm.process(scenes.observe(scenes.makePlace()), 3.0).update, PlaceUpdate::AddedNewPlace);
	EXPECT_EQ(fm.places(), 2u);
}

TEST(FabMap, MotionPriorFavoursTheNeighboursOfThePreviousMatch)
{
	SyntheticScenes scenes(kV, 40, 7);
	const auto model = trainedModel(scenes);
	// Places 3 and 20 look identical; the vehicle was just at place 19.
	std::vector<WordIds> route;
	for (int p = 0; p < 30; p++) route.push_back(scenes.makePlace());
	route[20] = route[3];
	auto run = [&](int spread) {
		FabMapOptions o = optionsForTests();
		o.motion_spread_places = spread;
		FabMap fm(model, o, FabMapVariant::InvertedIndex2);
		for (const auto& place : route) fm.addPlace(scenes.observe(place, 1.0, 0.0));
		fm.process(scenes.observe(route[19], 1.0, 0.0));
		const auto q = fm.query(scenes.observe(route[3], 1.0, 0.0));
		double p3 = 0, p20 = 0;
		for (const auto& c : q.candidates)
		{
			if (c.place == 3) p3 = c.probability;
			if (c.place == 20) p20 = c.probability;
		}
		return std::make_pair(p3, p20);
	};
	const auto [u3, u20] = run(0);
	EXPECT_NEAR(u3, u20, 1e-9) << "uniform prior: the two look-alikes tie";
	const auto [m3, m20] = run(1);
	EXPECT_GT(m20, 5 * m3) << "place 20 neighbours place 19";
}

TEST(FabMap, BadInputIsAnError)
{
	SyntheticScenes scenes(kV, 40, 8);
	FabMap fm(trainedModel(scenes), FabMapOptions{}, FabMapVariant::InvertedIndex2);
	EXPECT_THROW(fm.query({1, 2, kV}), std::invalid_argument);
	EXPECT_THROW(fm.addPlace({5, 3}), std::invalid_argument);
	EXPECT_THROW(fm.mergeIntoPlace(3, {1}), std::out_of_range);
	const auto empty = fm.query({});
	EXPECT_DOUBLE_EQ(empty.new_place_probability, 1.0) << "empty map: only a new place";
	auto no_samples = trainedModel(scenes, 0);
	EXPECT_THROW(FabMap(no_samples, FabMapOptions{}, FabMapVariant::InvertedIndex2), std::invalid_argument);
}

// Zipf words make the common ones appear at most places, where the index
// keeps them as complements within each sealed block; merges before and
// after sealing must still agree with the dense oracle.
TEST(FabMap, InvertedIndexEqualsDenseWithCommonWordsAndMerges)
{
	const uint32_t V = 500;
	for (uint32_t block_places : {32u, 50u, 4096u})
	{
		SCOPED_TRACE("block of " + std::to_string(block_places) + " places");
		SyntheticScenes scenes(V, 40, 12);
		scenes.useZipfWords();
		std::vector<WordIds> training;
		for (int i = 0; i < 300; i++) training.push_back(scenes.observe(scenes.makePlace()));
		const auto terms = std::make_shared<FabMapTerms>(learnChowLiuTree(training, V), 0.39, 0.005);
		auto dense = makeDenseFabMap1(terms);
		auto index = makeInvertedIndexFabMap2(terms, block_places);
		std::vector<WordIds> places;
		auto compare = [&](int queries) {
			for (int k = 0; k < queries; k++)
			{
				const WordIds z = scenes.observe(k % 2 ? places[k % places.size()] : scenes.makePlace());
				expectTheOraclesLikelihoods(*dense, *index, *terms, z);
			}
		};
		for (int round = 0; round < 4; round++)
		{
			for (int p = 0; p < 50; p++)
			{
				places.push_back(scenes.makePlace());
				const WordIds z = scenes.observe(places.back());
				ASSERT_EQ(dense->addPlace(z), index->addPlace(z));
			}
			for (int m = 0; m < 6; m++)
			{
				const uint32_t p = uint32_t((m * 37 + round * 11) % places.size());
				const WordIds z = scenes.observe(places[p]);
				dense->mergeIntoPlace(p, z);
				index->mergeIntoPlace(p, z);
			}
			compare(6);
		}
		// The most common word is seen at most places: the complement case ran.
		size_t with_top = 0;
		for (const auto& p : places) with_top += std::binary_search(p.begin(), p.end(), 0u);
		EXPECT_GT(with_top, places.size() * 6 / 10);
	}
}

// The open block chooses its complement words as it grows: twenty words
// seen at each of the first 64 places become complements at the reviews
// of 8 - 64 places and postings again at 128, when fewer than half of its
// places have them. Merges in either state, queries between the reviews
// and a block sealed while they are complements must all agree with the
// dense oracle.
TEST(FabMap, TheOpenBlocksComplementWordsFollowTheirFrequency)
{
	const uint32_t V = 500;
	const WordIds common = [] {
		WordIds w;
		for (uint32_t q = 0; q < 20; q++) w.push_back(q * 7 + 3);
		return w;
	}();
	auto withCommon = [&](const WordIds& z, bool with) {
		WordIds out;
		if (with)
			std::set_union(z.begin(), z.end(), common.begin(), common.end(), std::back_inserter(out));
		else
			std::set_difference(z.begin(), z.end(), common.begin(), common.end(), std::back_inserter(out));
		return out;
	};
	for (uint32_t block_places : {100u, 4096u})
	{
		SCOPED_TRACE("block of " + std::to_string(block_places) + " places");
		SyntheticScenes scenes(V, 40, 21);
		std::vector<WordIds> training;
		for (int i = 0; i < 300; i++) training.push_back(withCommon(scenes.observe(scenes.makePlace()), i % 2));
		const auto terms = std::make_shared<FabMapTerms>(learnChowLiuTree(training, V), 0.39, 0.005);
		auto dense = makeDenseFabMap1(terms);
		auto index = makeInvertedIndexFabMap2(terms, block_places);
		std::vector<WordIds> places;
		auto compare = [&] {
			for (int k = 0; k < 4; k++)
			{
				const WordIds z = withCommon(scenes.observe(places[(k * 13) % places.size()]), k < 2);
				expectTheOraclesLikelihoods(*dense, *index, *terms, z);
			}
		};
		auto merge = [&](uint32_t p) {
			const WordIds z = withCommon(scenes.observe(places[p]), p < 64);
			dense->mergeIntoPlace(p, z);
			index->mergeIntoPlace(p, z);
		};
		for (int p = 0; p < 150; p++)
		{
			places.push_back(scenes.makePlace());
			const WordIds z = withCommon(scenes.observe(places.back()), p < 64);
			ASSERT_EQ(dense->addPlace(z), index->addPlace(z));
			if (p == 40) merge(10);	 // first merge while the common words are complements
			if (p == 70) merge(66);
			if (p == 130) merge(5), merge(120);	 // after the review at 128
			if (p == 20 || p == 40 || p == 70 || p == 99 || p == 110 || p == 130 || p == 149) compare();
		}
	}
}
