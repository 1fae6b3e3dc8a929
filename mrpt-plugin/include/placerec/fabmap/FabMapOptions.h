/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How p(Z | new place) is estimated: the expectation of p(Z | L) over the
 * places the world could hold. */
enum class NewPlaceModel
{
	/** FAB-MAP's Monte-Carlo mean over the model's sampled training places.
	 * log p(Z | L) of unrelated places spreads over several nats, so the
	 * mean of S samples is ruled by its few largest terms and typically lies
	 * well below the expectation; a map of N > S places samples that tail
	 * better than the samples do, and the new-place probability of unseen
	 * scenes falls as the map grows. FAB-MAP's own model; the default until
	 * 2026-12-21. */
	SampledMean,
	/** The expectation under a Gaussian fit of the samples' log-likelihoods,
	 * exp(mean + variance / 2) (log p(Z | L) is a sum of many per-word
	 * terms), or the sampled mean where that is larger (a sample close to the
	 * query: a tail the fit misses). It does not depend on the sample count:
	 * the new-place probability of unseen scenes falls far less as the map
	 * grows (FAB-MAP benchmark, 1,000 samples: 0.99 / 0.94 / 0.86 at 1,000 /
	 * 10,000 / 100,000 places, the sampled mean 0.58 / 0.29 / 0.09). Real
	 * log-likelihoods' right tail is heavier than the fit's, so a map far
	 * larger than the sample still outgrows it; and where a vocabulary
	 * tells places apart weakly (the lidar stream's), the expectation is so
	 * far above the sampled mean that revisits lose their confidence. Not
	 * the default for that reason. */
	SampledLogNormal,
	/** The mean a map of the current size would have: the samples' body
	 * plus an exponential tail fitted above their 90th percentile, integrated
	 * up to the level the map's places reach (`new_place_tail_margin`); see
	 * sampledTailLogLikelihood(). A map of fewer places than the S samples
	 * is taken for one of S places; above S the estimate grows with the map,
	 * so unseen scenes stay new at any map size (the FAB-MAP benchmark: 0.95
	 * / 0.98 / 0.99 at 1,000 / 10,000 / 100,000 places) while revisits keep
	 * their best candidate and confidence. The default: it only rescales
	 * the places' posteriors against the new place, so their ranks, and the
	 * hypotheses verified at threshold 0, are the sampled mean's. */
	SampledTail,
	/** One average place whose words have their prior probabilities. */
	MeanField
};

/** FAB-MAP's detector model, place prior, new-place model and the handling
 * of repeated frames of one place. One instance per sensor stream. */
struct FabMapOptions : public OptionsBase<FabMapOptions>
{
	static constexpr const char* kSection = "fabmap";
	/** loop_probability_threshold's default (the evaluator counts at it). */
	static constexpr double kDefaultLoopProbabilityThreshold = 0.0;

	/** Detector model p(z|e): a word is detected with probability
	 * `detector_true_positive` when its scene element is present, and
	 * `detector_false_positive` when it is not (FAB-MAP's 0.39 / 0.005). */
	double detector_true_positive = 0.39;
	double detector_false_positive = 0.005;
	/** Prior probability that a frame shows a place not in the map. */
	double new_place_prior = 0.9;
	/** p(Z | new place); see NewPlaceModel. */
	NewPlaceModel new_place_model = NewPlaceModel::SampledTail;
	/** SampledTail: the tail is integrated up to the level that the map's
	 * places exceed with probability 1 - exp(-e^-margin) (2: 13%). */
	double new_place_tail_margin = 2.0;
	/** The last N places are not candidates: consecutive frames always look
	 * alike, and are not loops. */
	int exclude_recent_places = 5;
	/** Motion prior: a share `motion_weight` of the place prior follows the
	 * previous posterior, spread over +-`motion_spread_places` neighbours;
	 * the rest is uniform. 0 places: a uniform prior. */
	int motion_spread_places = 0;
	double motion_weight = 0.5;
	/** A tentative loop needs a posterior above this. 0: every frame is one
	 * and verification judges FAB-MAP's best candidates (the loop
	 * detector's max_hypotheses). The paper's 0.99 made FAB-MAP the judge;
	 * 0.5 (a revisit more probable than a new place) left true revisits
	 * unverified wherever the lidar words spread the posterior over
	 * look-alike places: on the tuning worlds 0 found 8 - 53% more OR loops
	 * than 0.5 (urban 301 130 -> 151, 302 112 -> 121, rural 401 36 -> 55,
	 * 402 55 -> 65), none false. */
	double loop_probability_threshold = kDefaultLoopProbabilityThreshold;
	/** How many candidates each query reports (the loop detector raises it
	 * to its max_hypotheses: LoopDetectionOptions::reportingHypotheses). */
	int top_candidates = 10;
	/** Keyframes: a frame whose words overlap the last place's by more than
	 * this Jaccard similarity, or that is closer than the distance to it, is
	 * not added as a new place (1 and 0 switch the rules off). */
	double keyframe_max_similarity = 1.0;
	double keyframe_min_distance_m = 0.0;
	/** Merge a confident revisit into the place's model instead of adding a
	 * new place, so a loop driven again and again keeps one place. */
	bool merge_revisits = false;
	double merge_threshold = 0.99;

	template <class V>
	void visitFields(V& v)
	{
		v.real("detector_true_positive", detector_true_positive, 1e-6, 0.999999, "p(z=1 | e=1)");
		v.real("detector_false_positive", detector_false_positive, 1e-9, 0.5, "p(z=1 | e=0)");
		v.real("new_place_prior", new_place_prior, 1e-6, 0.999999, "prior of a new place");
		v.enumeration(
			"new_place_model", new_place_model,
			{{"sampling", NewPlaceModel::SampledMean},
			 {"sampling_lognormal", NewPlaceModel::SampledLogNormal},
			 {"sampling_tail", NewPlaceModel::SampledTail},
			 {"mean_field", NewPlaceModel::MeanField}},
			"p(Z | new place)");
		v.real("new_place_tail_margin", new_place_tail_margin, 0.0, 20.0, "sampling_tail: log-count margin");
		v.integer("exclude_recent_places", exclude_recent_places, 0, 1000000, "places");
		v.integer("motion_spread_places", motion_spread_places, 0, 1000, "places (0: uniform prior)");
		v.real("motion_weight", motion_weight, 0.0, 1.0, "share of the prior following motion");
		v.real("loop_probability_threshold", loop_probability_threshold, 0.0, 1.0, "tentative loop");
		v.integer("top_candidates", top_candidates, 1, 10000, "candidates reported per query");
		v.real("keyframe_max_similarity", keyframe_max_similarity, 0.0, 1.0, "Jaccard, 1: off");
		v.real("keyframe_min_distance_m", keyframe_min_distance_m, 0.0, 10000.0, "metres, 0: off");
		v.flag("merge_revisits", merge_revisits, "merge confident revisits into the place");
		v.real("merge_threshold", merge_threshold, 0.0, 1.0, "posterior needed to merge");
	}
};

}  // namespace placerec
