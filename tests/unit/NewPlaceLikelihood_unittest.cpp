/* Multi-sensor place recognition (placerec). */
// The new-place estimators against log-likelihoods of known distribution:
// the mean likelihood of a map of N places drawn from it, sampled many
// times, is the oracle the map-size-aware estimate must track.
#include <gtest/gtest.h>
#include <placerec/fabmap/NewPlaceLikelihood.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace placerec;

namespace
{
std::vector<double> exponentialDraws(size_t n, double scale, std::mt19937_64& rng)
{
	std::exponential_distribution<double> d(1.0 / scale);
	std::vector<double> v(n);
	for (double& x : v) x = d(rng);
	return v;
}

/** Sorted log mean likelihoods of `maps` maps of `places` places each. */
std::vector<double> mapLogMeans(uint32_t places, double scale, int maps, std::mt19937_64& rng)
{
	std::vector<double> out;
	for (int m = 0; m < maps; m++) out.push_back(sampledMeanLogLikelihood(exponentialDraws(places, scale, rng)));
	std::sort(out.begin(), out.end());
	return out;
}

double quantile(const std::vector<double>& sorted, double q) { return sorted[size_t(q * double(sorted.size() - 1))]; }
}  // namespace

TEST(NewPlaceLikelihood, EveryEstimateMovesWithAShiftOfTheLogLikelihoods)
{
	std::mt19937_64 rng(3);
	const std::vector<double> ll = exponentialDraws(1000, 3.0, rng);
	std::vector<double> shifted(ll);
	for (double& x : shifted) x -= 1234.5;	// real log-likelihoods: -1000s of nats
	EXPECT_NEAR(sampledMeanLogLikelihood(shifted), sampledMeanLogLikelihood(ll) - 1234.5, 1e-9);
	EXPECT_NEAR(sampledLogNormalLogLikelihood(shifted), sampledLogNormalLogLikelihood(ll) - 1234.5, 1e-9);
	for (uint32_t n : {10u, 1000u, 100000u})
		EXPECT_NEAR(sampledTailLogLikelihood(shifted, n, 2.0), sampledTailLogLikelihood(ll, n, 2.0) - 1234.5, 1e-9);
}

TEST(NewPlaceLikelihood, TheTailFitRecoversAnExponentialsScale)
{
	std::mt19937_64 rng(4);
	const ExponentialTail t = fitExponentialTail(exponentialDraws(20000, 3.0, rng));
	EXPECT_NEAR(t.scale, 3.0, 0.15);  // memoryless: the excess over any threshold is Exp(3)
	EXPECT_NEAR(t.threshold, 3.0 * std::log(10.0), 0.3);  // the 90th percentile
	EXPECT_NEAR(t.share, 0.1, 0.001);
	EXPECT_EQ(fitExponentialTail(exponentialDraws(40, 3.0, rng)).scale, 0.0) << "4 samples above: no fit";
}

// A heavy tail (scale 3: the mean of N places is ruled by the largest of
// them and grows without bound): the map-size-aware estimate from 1,000
// samples lies between the median and the 95th percentile of the maps'
// means at every size; the sampled mean falls below nearly all large maps.
TEST(NewPlaceLikelihood, TheTailEstimateTracksTheMeanOfMapsOfAnySize)
{
	std::mt19937_64 rng(5);
	const std::vector<double> samples = exponentialDraws(1000, 3.0, rng);
	for (uint32_t places : {1000u, 10000u, 100000u})
	{
		const std::vector<double> maps = mapLogMeans(places, 3.0, 100, rng);
		const double estimate = sampledTailLogLikelihood(samples, places, 2.0);
		EXPECT_GE(estimate, quantile(maps, 0.5)) << places << " places";
		EXPECT_LE(estimate, quantile(maps, 0.95)) << places << " places";
		EXPECT_NEAR(sampledTailLogLikelihood(samples, places, 0.0), quantile(maps, 0.5), 3.0)
			<< places << " places, margin 0";
		if (places == 100000) EXPECT_LT(sampledMeanLogLikelihood(samples), quantile(maps, 0.1));
	}
	EXPECT_LE(sampledTailLogLikelihood(samples, 100, 2.0), sampledTailLogLikelihood(samples, 1000, 2.0));
	EXPECT_LE(sampledTailLogLikelihood(samples, 1000, 2.0), sampledTailLogLikelihood(samples, 1000, 3.0));
}

// A light tail (scale 0.5: E[e^X] = 2 exists and the mean of N places
// converges to it): every estimate is near log 2, whatever the map's size.
TEST(NewPlaceLikelihood, ALightTailConvergesToTheExpectation)
{
	std::mt19937_64 rng(6);
	const std::vector<double> samples = exponentialDraws(1000, 0.5, rng);
	EXPECT_NEAR(sampledMeanLogLikelihood(samples), std::log(2.0), 0.1);
	for (uint32_t places : {1000u, 1000000u})
		EXPECT_NEAR(sampledTailLogLikelihood(samples, places, 2.0), std::log(2.0), 0.12) << places;
}

TEST(NewPlaceLikelihood, TooFewSamplesForATailGiveTheSampledMean)
{
	std::mt19937_64 rng(7);
	const std::vector<double> samples = exponentialDraws(30, 3.0, rng);
	EXPECT_DOUBLE_EQ(sampledTailLogLikelihood(samples, 100000, 2.0), sampledMeanLogLikelihood(samples));
	EXPECT_EQ(sampledTailLogLikelihood({}, 10, 2.0), -std::numeric_limits<double>::infinity());
}

// A map of fewer places than the samples reaches less far into the tail
// than they do, and the fit would extrapolate under them: it is estimated as
// a map of as many places as the samples, and a larger map grows from there.
TEST(NewPlaceLikelihood, AMapSmallerThanTheSamplesIsEstimatedAsOneOfTheirSize)
{
	std::mt19937_64 rng(8);
	const std::vector<double> samples = exponentialDraws(1000, 3.0, rng);
	const double at_samples = sampledTailLogLikelihood(samples, 1000, 2.0);
	for (uint32_t places : {0u, 1u, 40u, 999u})
		EXPECT_DOUBLE_EQ(sampledTailLogLikelihood(samples, places, 2.0), at_samples) << places << " places";
	EXPECT_LT(at_samples, sampledTailLogLikelihood(samples, 10000, 2.0));
}
