/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/Vocabulary.h>

#include <vector>

namespace placerec
{
/** A hierarchical index over a vocabulary's words for fast, approximate
 * quantisation (in the spirit of Nister and Stewenius' vocabulary tree):
 * the words are clustered by k-means into `branching` groups, recursively,
 * until a group holds at most `leaf_size` words. A descriptor is searched
 * best bin first: it descends to the nearest group centroid at each level,
 * remembering the other branches by their centroid's distance, takes the
 * exact nearest word of the leaf it reaches, then of the leaves reached
 * from the nearest remembered branches, `leaves_checked` leaves in all
 * (more leaves: nearer exact quantisation, proportionally slower).
 *
 * The tree is built from the vocabulary alone (deterministically), so
 * vocabulary files need not store it. Its agreement with exact quantisation
 * is measured (tests, benchmarks), not assumed. The tree keeps a reference
 * to the vocabulary, which must outlive it. */
class VocabularyTree
{
   public:
	explicit VocabularyTree(
		const Vocabulary& vocabulary, int branching = 16, int leaf_size = 48, int leaves_checked = 4,
		uint64_t seed = 1);

	/** The (approximately) nearest word of each descriptor. */
	std::vector<uint32_t> quantise(const DescriptorMatrix& descriptors) const;
	WordIds appearance(const DescriptorMatrix& descriptors) const;

	size_t nodes() const { return m_nodes.size(); }

   private:
	struct Node
	{
		DescriptorMatrix centroids;	 ///< of the children; empty at a leaf
		Eigen::VectorXf centroid_norms;
		std::vector<int> children;
		std::vector<uint32_t> words;  ///< at a leaf
	};
	int build(const std::vector<uint32_t>& words, uint64_t seed);
	uint32_t nearestInLeaf(const Node& leaf, const float* x, float& best) const;

	const Vocabulary& m_vocabulary;
	int m_branching, m_leaf_size, m_leaves_checked;
	std::vector<Node> m_nodes;
};

}  // namespace placerec
