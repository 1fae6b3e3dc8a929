/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/ChowLiuTree.h>

#include <string>
#include <vector>

namespace placerec
{
/** What FAB-MAP learns offline for one sensor stream: the Chow-Liu tree of
 * its vocabulary and a sample of training places for the new-place
 * likelihood (FAB-MAP's sampling approximation of p(Z | new place)). */
struct FabMapModel
{
	/** The vocabulary the word ids refer to (its checksum) and its size. */
	std::string vocabulary_id;
	ChowLiuTree tree;
	std::vector<WordIds> new_place_samples;

	uint32_t vocabularySize() const { return tree.vocabularySize(); }
	/** Throws std::invalid_argument when the tree is invalid or a sample does
	 * not fit the vocabulary. */
	void validate() const;
};

/** Learns the model from training appearance vectors: the Chow-Liu tree from
 * all of them, and up to `max_samples` of them, evenly spaced through the
 * training set, as new-place samples. */
FabMapModel learnFabMapModel(
	const std::vector<WordIds>& training, uint32_t vocabulary_size, double laplace_alpha,
	size_t max_samples, std::string vocabulary_id = {});

/** Versioned binary file with a checksum; written atomically. Loading throws
 * InputError naming the file when it is missing, truncated, of another
 * format version, corrupt (checksum), or when its tree does not match its
 * vocabulary size. */
void saveFabMapModel(const std::string& path, const FabMapModel& model);
FabMapModel loadFabMapModel(const std::string& path);

}  // namespace placerec
