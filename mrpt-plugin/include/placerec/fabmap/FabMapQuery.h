/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace placerec
{
struct PlaceProbability
{
	uint32_t place = 0;
	double probability = 0;
	double log_likelihood = 0;	///< log p(Z | L_place)
};

/** The answer to one query: the posterior's best candidates (descending)
 * and the probability that the frame is a new place. */
struct FabMapQuery
{
	std::vector<PlaceProbability> candidates;
	double new_place_probability = 1;
	double new_place_log_likelihood = 0;
	uint32_t places_in_map = 0;
	/** Places 0 .. eligible_places - 1 could be candidates; the most recent
	 * ones ([fabmap] exclude_recent_places) could not. */
	uint32_t eligible_places = 0;

	/** The best candidate when its probability reaches `threshold`. */
	std::optional<PlaceProbability> tentativeLoop(double threshold) const
	{
		if (!candidates.empty() && candidates.front().probability >= threshold) return candidates.front();
		return std::nullopt;
	}
};

}  // namespace placerec
