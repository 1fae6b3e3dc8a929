/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How placerec-train learns a stream's FAB-MAP model. */
struct FabMapTrainingOptions : public OptionsBase<FabMapTrainingOptions>
{
	static constexpr const char* kSection = "fabmap_training";

	/** Use every N-th training frame: consecutive frames repeat each other
	 * (the paper subsamples its training data). */
	int subsample_every = 1;
	/** Laplace smoothing of the Chow-Liu tree's probabilities. */
	double laplace_alpha = 1.0;
	/** Training frames kept as new-place samples (evenly spaced). */
	int new_place_samples = 1000;

	template <class V>
	void visitFields(V& v)
	{
		v.integer("subsample_every", subsample_every, 1, 100000, "frames");
		v.real("laplace_alpha", laplace_alpha, 1e-6, 100.0, "pseudo-counts");
		v.integer("new_place_samples", new_place_samples, 1, 10000000, "frames");
	}
};

}  // namespace placerec
