/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <vector>

namespace placerec
{
/** log p(Z | new place) estimated from log p(Z | L_s) of the model's S
 * sampled training places (the estimators behind NewPlaceModel). An empty
 * `ll` gives -infinity. */

/** log of the sampled places' mean likelihood (FAB-MAP's Monte-Carlo mean). */
double sampledMeanLogLikelihood(const std::vector<double>& ll);

/** log of exp(mean + variance / 2) of the samples' log-likelihoods, or the
 * sampled mean where that is larger. */
double sampledLogNormalLogLikelihood(const std::vector<double>& ll);

/** The exponential tail fitted above the samples' 90th percentile: a share
 * `share` of log-likelihoods lie above `threshold`, by Exp(`scale`) nats. */
struct ExponentialTail
{
	double threshold = 0;
	double scale = 0;
	double share = 0;
};
/** The fit; scale 0 when fewer than kMinTailSamples samples lie above the
 * threshold. */
ExponentialTail fitExponentialTail(const std::vector<double>& ll);
constexpr int kMinTailSamples = 5;

/** The mean likelihood a map of `places` unrelated places would have:
 * log-likelihoods of unrelated places have a right tail that is close to
 * exponential with a scale of several nats, so the mean of N of them is ruled
 * by its largest few and grows with N; FAB-MAP's mean over S samples is the
 * typical mean of S places, and a map of N >> S places outgrows it (the
 * new-place probability of scenes not in the map falls with the map's size).
 *
 * This estimate is the samples' body (below the tail's threshold) plus the
 * fitted tail integrated up to the level that the map's N places exceed
 * with probability 1 - exp(-e^-margin) (margin 2: 13%): the mean a map of N
 * places has unless its largest terms are unusually large. Log-likelihood
 * tails whose mean excess falls with the threshold (log-concave, as measured
 * on the FAB-MAP benchmark's data: 4.2 nats above the 90th percentile, 2.3
 * above the 99.99th) lie below the fitted exponential, so the estimate errs
 * high, towards calling a scene new, as the map grows. A map of fewer
 * places than the samples is estimated as one of as many places as the
 * samples (the samples' typical mean, from the fitted tail rather than their
 * largest few terms); fewer than kMinTailSamples samples above the
 * threshold: the sampled mean. */
double sampledTailLogLikelihood(const std::vector<double>& ll, uint32_t places, double margin);

}  // namespace placerec
