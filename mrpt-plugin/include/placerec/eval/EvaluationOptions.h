/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>
#include <placerec/fabmap/FabMapOptions.h>

namespace placerec
{
/** What counts as a true loop and a true revisit ([evaluation]). */
struct EvaluationOptions : public OptionsBase<EvaluationOptions>
{
	static constexpr const char* kSection = "evaluation";

	/** A loop is a true positive when the ground-truth positions of its two
	 * frames are at most this far apart. */
	double true_distance_m = 8.0;
	/** ... and, reported separately, its transform agrees with the
	 * ground-truth relative pose within these. */
	double max_translation_error_m = 1.0;
	double max_rotation_error_deg = 5.0;
	/** A query frame has a revisit available when an earlier frame, at
	 * least this many seconds earlier, is within true_distance_m. */
	double exclusion_window_s = 30.0;
	/** The FAB-MAP probability threshold the tables count at: loops of a
	 * run made with a lower threshold are counted only from this one up.
	 * The detector's default ([fabmap] loop_probability_threshold). */
	double loop_threshold = FabMapOptions::kDefaultLoopProbabilityThreshold;
	/** A true loop is "reverse" when the two frames' headings differ by
	 * more than this. */
	double reverse_angle_deg = 90.0;
	/** The recall breakdown counts a revisit query whose true place is
	 * among FAB-MAP's best this many candidates. */
	int breakdown_top_k = 5;

	template <class V>
	void visitFields(V& v)
	{
		v.real("true_distance_m", true_distance_m, 0.0, 1e6, "metres");
		v.real("max_translation_error_m", max_translation_error_m, 0.0, 1e6, "metres");
		v.real("max_rotation_error_deg", max_rotation_error_deg, 0.0, 180.0, "degrees");
		v.real("exclusion_window_s", exclusion_window_s, 0.0, 1e9, "seconds");
		v.real("loop_threshold", loop_threshold, 0.0, 1.0, "FAB-MAP probability");
		v.real("reverse_angle_deg", reverse_angle_deg, 0.0, 180.0, "degrees");
		v.integer("breakdown_top_k", breakdown_top_k, 1, 1000, "candidates");
	}
};

}  // namespace placerec
