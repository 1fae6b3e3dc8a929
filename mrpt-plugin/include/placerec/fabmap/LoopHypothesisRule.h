/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMapQuery.h>

#include <cstddef>
#include <vector>

namespace placerec
{
/** Which of a query's candidates a tentative loop verifies. A revisit's
 * posterior is often split between neighbouring places of one street (two
 * frames a few metres either side of the query) or between the place and
 * its look-alikes; the best candidate alone then misses the loop, or picks
 * the look-alike. The hypotheses are the best `max_hypotheses` candidates
 * whose posterior reaches `floor`; the query is a tentative loop when
 * together they reach `threshold` (the frame revisits one of them with
 * that probability), and verification decides which, if any. With one
 * hypothesis and floor = threshold this is FAB-MAP's best candidate above
 * the threshold. */
struct LoopHypothesisRule
{
	double threshold = 0.99;
	double floor = 0.99;
	size_t max_hypotheses = 1;

	/** The hypotheses, best first: empty when the query is no tentative loop. */
	std::vector<PlaceProbability> hypotheses(const FabMapQuery& q) const
	{
		std::vector<PlaceProbability> out;
		for (const auto& c : q.candidates)
		{
			if (out.size() >= max_hypotheses || c.probability < floor) break;
			out.push_back(c);
		}
		if (out.empty() || mass(out) < threshold) out.clear();
		return out;
	}
	/** Their summed posterior (the tentative loop's probability). */
	static double mass(const std::vector<PlaceProbability>& hypotheses)
	{
		double m = 0;
		for (const auto& h : hypotheses) m += h.probability;
		return m;
	}
};

}  // namespace placerec
