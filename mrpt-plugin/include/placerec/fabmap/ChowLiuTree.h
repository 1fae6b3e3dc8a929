/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/AppearanceVector.h>

#include <cstdint>
#include <vector>

namespace placerec
{
/** The Chow-Liu tree of a vocabulary: the maximum-mutual-information spanning
 * tree over word co-occurrence in training frames, the best tree-shaped
 * approximation of the joint distribution of the words (Chow and Liu 1968;
 * FAB-MAP, Cummins and Newman 2008, section III-B).
 *
 * Each word q has a parent (the root has none) and the statistics FAB-MAP
 * needs: the marginal p(z_q = 1) and the conditionals p(z_q = 1 | z_p = 0)
 * and p(z_q = 1 | z_p = 1), all Laplace-smoothed. */
struct ChowLiuTree
{
	static constexpr int32_t kNoParent = -1;

	uint32_t root = 0;
	std::vector<int32_t> parent;
	std::vector<double> p_present;	///< p(z_q = 1)
	std::vector<double> p_present_given_parent_absent;	///< p(z_q=1 | z_p=0)
	std::vector<double> p_present_given_parent_present;	 ///< p(z_q=1 | z_p=1)
	/** Children of each word, flat (CSR): children of q are
	 * child_words[child_offsets[q] .. child_offsets[q+1]). */
	std::vector<uint32_t> child_offsets, child_words;
	/** Number of training frames the statistics come from. */
	uint32_t training_frames = 0;

	uint32_t vocabularySize() const { return uint32_t(parent.size()); }
	/** Throws std::invalid_argument when the arrays disagree in size, a parent
	 * is out of range, or the parent links do not form one tree. */
	void validate() const;
	/** Recomputes the children lists from `parent`. */
	void buildChildren();
};

/** Mutual information (nats) of two binary words from counts over n frames:
 * c_i and c_j frames hold each word, c_ij hold both. */
double mutualInformation(uint32_t c_i, uint32_t c_j, uint32_t c_ij, uint32_t n);

/** Learns the tree from training appearance vectors.
 *
 * Algorithm: Prim's maximum spanning tree over the implicit complete graph,
 * O(V^2 + sum over frames of |Z|^2) time and O(V) memory: when a word joins
 * the tree, its co-occurrence counts with every word come from an inverted
 * index over the training frames into one dense counter array, and every
 * pair's mutual information, co-occurring or not, follows from the counts.
 * No V x V matrix is ever stored. The root is the most frequent word (ties:
 * lowest id). `laplace_alpha` smooths the probabilities.
 *
 * Throws std::invalid_argument for an empty training set, a vocabulary of
 * size 0, or a training vector that fails checkAppearanceVector(). */
ChowLiuTree learnChowLiuTree(
	const std::vector<WordIds>& training, uint32_t vocabulary_size, double laplace_alpha = 1.0);

}  // namespace placerec
