/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMapTerms.h>

#include <memory>
#include <vector>

namespace placerec
{
/** The places of a FAB-MAP map and log p(Z | L_j) for each of them. Two
 * implementations compute the same numbers: DenseFabMap1 (every word of
 * every place, the oracle) and InvertedIndexFabMap2 (only the postings of
 * the query's active words). */
class PlaceLikelihoods
{
   public:
	virtual ~PlaceLikelihoods() = default;
	/** A new place from one observation; returns its index. */
	virtual uint32_t addPlace(const WordIds& z) = 0;
	/** One more observation of an existing place. */
	virtual void mergeIntoPlace(uint32_t place, const WordIds& z) = 0;
	/** out[j] = log p(Z | L_j) for every place j. */
	virtual void logLikelihoods(const FabMapTerms::Query& query, std::vector<double>& out) const = 0;
	virtual uint32_t places() const = 0;
	/** Bytes held by the places' models and the index. */
	virtual size_t memoryBytes() const = 0;
};

/** FAB-MAP 1.0, dense: O(places x vocabulary) per query. */
std::unique_ptr<PlaceLikelihoods> makeDenseFabMap1(std::shared_ptr<const FabMapTerms> terms);
/** FAB-MAP 2.0, inverted index: O(postings of the active words) per query.
 * Places are indexed in blocks of `block_places` (1 to 32,768; the default
 * keeps a block's likelihoods in the L1 cache; tests use small blocks to
 * run the sealed-block code on small maps). */
std::unique_ptr<PlaceLikelihoods> makeInvertedIndexFabMap2(
	std::shared_ptr<const FabMapTerms> terms, uint32_t block_places = 4096);

}  // namespace placerec
