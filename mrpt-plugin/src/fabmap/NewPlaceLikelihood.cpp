/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/NewPlaceLikelihood.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace placerec
{
namespace
{
double logAddExp(double a, double b)
{
	if (a < b) std::swap(a, b);
	if (!std::isfinite(b)) return a;
	return a + std::log1p(std::exp(b - a));
}

/** log sum of exp(v) over values at most `upto`. Terms more than 60 nats
 * below the largest are skipped, as in FabMap::query()'s normaliser: each
 * is below e^-60 of it, so a thousand of them change the sum by less than
 * 1e-23, and most samples fall there. */
double logSumExpUpTo(const std::vector<double>& v, double upto)
{
	double mx = -std::numeric_limits<double>::infinity();
	for (double x : v)
		if (x <= upto) mx = std::max(mx, x);
	if (!std::isfinite(mx)) return mx;
	const double cutoff = mx - 60.0;
	double s = 0;
	for (double x : v)
		if (x <= upto && x > cutoff) s += std::exp(x - mx);
	return mx + std::log(s);
}

/** log of the integral of e^y over the Exp(scale) density from 0 to T:
 * (e^{T (scale - 1) / scale} - 1) / (scale - 1); T when the scale is 1. */
double logTailIntegral(double T, double scale)
{
	if (T <= 0) return -std::numeric_limits<double>::infinity();
	const double b1 = scale - 1;
	if (std::abs(b1) < 1e-9) return std::log(T);
	const double x = T * b1 / scale;
	if (x > 30) return x + std::log1p(-std::exp(-x)) - std::log(b1);
	return std::log(std::expm1(x) / b1);
}
}  // namespace

double sampledMeanLogLikelihood(const std::vector<double>& ll)
{
	if (ll.empty()) return -std::numeric_limits<double>::infinity();
	return logSumExpUpTo(ll, std::numeric_limits<double>::infinity()) - std::log(double(ll.size()));
}

double sampledLogNormalLogLikelihood(const std::vector<double>& ll)
{
	const double sampled_mean = sampledMeanLogLikelihood(ll);
	if (ll.empty()) return sampled_mean;
	double mean = 0;
	for (double x : ll) mean += x;
	mean /= double(ll.size());
	double variance = 0;
	for (double x : ll) variance += (x - mean) * (x - mean);
	variance /= double(std::max<size_t>(1, ll.size() - 1));
	return std::max(sampled_mean, mean + 0.5 * variance);
}

ExponentialTail fitExponentialTail(const std::vector<double>& ll)
{
	ExponentialTail tail;
	const size_t above = ll.size() / 10;
	if (above < size_t(kMinTailSamples)) return tail;
	std::vector<double> sorted(ll);
	const auto cut = sorted.end() - std::ptrdiff_t(above);
	std::nth_element(sorted.begin(), cut - 1, sorted.end());
	tail.threshold = *(cut - 1);
	// Exceedances of the largest value below the tail: the exponential's
	// maximum-likelihood scale is their mean.
	double excess = 0;
	size_t n = 0;
	for (double x : ll)
		if (x > tail.threshold)
		{
			excess += x - tail.threshold;
			n++;
		}
	if (n < size_t(kMinTailSamples) || excess <= 0) return ExponentialTail{};
	tail.scale = excess / double(n);
	tail.share = double(n) / double(ll.size());
	return tail;
}

double sampledTailLogLikelihood(const std::vector<double>& ll, uint32_t places, double margin)
{
	// A map of fewer places than the samples is taken for one of as many
	// places as the samples: below a tenth of them the fitted tail would
	// hold under one of its places, and the estimate would fall under what
	// the samples themselves show (small maps called revisits too readily).
	places = std::max(places, uint32_t(ll.size()));
	const ExponentialTail tail = fitExponentialTail(ll);
	if (tail.scale <= 0) return sampledMeanLogLikelihood(ll);
	// The map's draws that fall in the tail: share * N; its largest exceeds
	// T = scale * (ln(share * N) + margin) with probability
	// 1 - exp(-e^-margin).
	const double in_tail = tail.share * double(std::max<uint32_t>(places, 1));
	const double T = tail.scale * (std::log(in_tail) + margin);
	const double log_S = std::log(double(ll.size()));
	const double log_body = logSumExpUpTo(ll, tail.threshold) - log_S;
	const double log_tail = std::log(tail.share) + tail.threshold + logTailIntegral(T, tail.scale);
	return logAddExp(log_body, log_tail);
}

}  // namespace placerec
