/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How placerec-train learns a stream's vocabulary by k-means. */
struct VocabularyTrainingOptions : public OptionsBase<VocabularyTrainingOptions>
{
	static constexpr const char* kSection = "vocabulary_training";

	int words = 3000;
	int max_iterations = 20;
	/** Lloyd stops when fewer than this share of descriptors change word. */
	double tolerance = 0.001;
	int seed = 1;
	/** Use every N-th frame (consecutive frames repeat each other). */
	int subsample_every = 1;
	/** At most this many descriptors, evenly spaced, are clustered. */
	int max_descriptors = 1000000;

	template <class V>
	void visitFields(V& v)
	{
		v.integer("words", words, 1, 10000000, "vocabulary size");
		v.integer("max_iterations", max_iterations, 1, 10000, "Lloyd iterations");
		v.real("tolerance", tolerance, 0.0, 1.0, "share of descriptors changing word");
		v.integer("seed", seed, 0, 2147483647, "random seed");
		v.integer("subsample_every", subsample_every, 1, 100000, "frames");
		v.integer("max_descriptors", max_descriptors, 1, 2000000000, "descriptors clustered");
	}
};

}  // namespace placerec
