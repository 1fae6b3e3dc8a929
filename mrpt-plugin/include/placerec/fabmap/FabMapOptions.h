/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** FAB-MAP's detector model, place prior, new-place model and the handling
 * of repeated frames of one place. One instance per sensor stream. */
struct FabMapOptions : public OptionsBase<FabMapOptions>
{
	static constexpr const char* kSection = "fabmap";

	/** Detector model p(z|e): a word is detected with probability
	 * `detector_true_positive` when its scene element is present, and
	 * `detector_false_positive` when it is not (FAB-MAP's 0.39 / 0.005). */
	double detector_true_positive = 0.39;
	double detector_false_positive = 0.005;
	/** Prior probability that a frame shows a place not in the map. */
	double new_place_prior = 0.9;
	/** p(Z | new place): "sampling" averages the likelihood of the model's
	 * sampled training places; "mean_field" uses one average place whose
	 * words have their prior probabilities. */
	std::string new_place_model = "sampling";
	/** The last N places are not candidates: consecutive frames always look
	 * alike, and are not loops. */
	int exclude_recent_places = 5;
	/** Motion prior: a share `motion_weight` of the place prior follows the
	 * previous posterior, spread over +-`motion_spread_places` neighbours;
	 * the rest is uniform. 0 places: a uniform prior. */
	int motion_spread_places = 0;
	double motion_weight = 0.5;
	/** A tentative loop needs a posterior above this (the paper: 0.99). */
	double loop_probability_threshold = 0.99;
	/** How many candidates each query reports. */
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
		v.choice("new_place_model", new_place_model, {"sampling", "mean_field"}, "p(Z | new place)");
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
