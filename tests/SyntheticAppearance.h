/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/AppearanceVector.h>

#include <random>
#include <vector>

namespace placerec::test
{
/** Synthetic places with exact ground truth: each place is a set of scene
 * elements (words that its objects generate); an observation detects each
 * element with `p_detect` and adds spurious words with `p_spurious`. */
class SyntheticScenes
{
   public:
	SyntheticScenes(uint32_t vocabulary_size, uint32_t elements_per_place, uint64_t seed)
		: m_V(vocabulary_size), m_elements(elements_per_place), m_rng(seed)
	{
	}

	/** Word frequencies follow Zipf's law, p(rank r) ~ 1 / (r + 10), as
	 * visual and shape words do: a few words are common to many places. */
	void useZipfWords()
	{
		std::vector<double> w(m_V);
		for (uint32_t r = 0; r < m_V; r++) w[r] = 1.0 / (r + 10.0);
		m_zipf = std::discrete_distribution<uint32_t>(w.begin(), w.end());
		m_use_zipf = true;
	}

	/** A new random place. */
	WordIds makePlace()
	{
		std::uniform_int_distribution<uint32_t> uniform(0, m_V - 1);
		WordIds e;
		while (e.size() < m_elements)
		{
			for (size_t k = e.size(); k < m_elements; k++) e.push_back(m_use_zipf ? m_zipf(m_rng) : uniform(m_rng));
			normaliseAppearanceVector(e);
		}
		return e;
	}

	/** One noisy observation of a place. */
	WordIds observe(const WordIds& place, double p_detect = 0.85, double p_spurious = 0.002)
	{
		std::bernoulli_distribution detect(p_detect);
		WordIds z;
		for (uint32_t w : place)
			if (detect(m_rng)) z.push_back(w);
		// Spurious words: a binomial count of uniformly drawn words.
		std::binomial_distribution<uint32_t> spurious(m_V, p_spurious);
		std::uniform_int_distribution<uint32_t> word(0, m_V - 1);
		for (uint32_t k = spurious(m_rng); k > 0; k--) z.push_back(word(m_rng));
		normaliseAppearanceVector(z);
		return z;
	}

	std::mt19937_64& rng() { return m_rng; }

   private:
	uint32_t m_V, m_elements;
	std::mt19937_64 m_rng;
	std::discrete_distribution<uint32_t> m_zipf;
	bool m_use_zipf = false;
};

}  // namespace placerec::test
