/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <vector>

namespace placerec
{
/** A frame's binary appearance vector Z_k, stored sparsely: the ids of the
 * words present (z_i = 1), strictly increasing. */
using WordIds = std::vector<uint32_t>;

/** Throws std::invalid_argument naming the offending id when `z` is not
 * strictly increasing or holds an id >= vocabulary_size. */
void checkAppearanceVector(const WordIds& z, uint32_t vocabulary_size);

/** Sorts and de-duplicates. */
void normaliseAppearanceVector(WordIds& z);

/** |a ∩ b| / |a ∪ b| (1 for two empty vectors). */
double jaccardSimilarity(const WordIds& a, const WordIds& b);

}  // namespace placerec
