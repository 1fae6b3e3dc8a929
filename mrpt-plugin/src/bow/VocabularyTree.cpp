/* Multi-sensor place recognition (placerec). */
#include <placerec/bow/VocabularyTree.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>

namespace placerec
{
VocabularyTree::VocabularyTree(
	const Vocabulary& vocabulary, int branching, int leaf_size, int leaves_checked, uint64_t seed)
	: m_vocabulary(vocabulary), m_branching(branching), m_leaf_size(leaf_size), m_leaves_checked(leaves_checked)
{
	if (branching < 2 || leaf_size < 1 || leaves_checked < 1)
		throw std::invalid_argument("vocabulary tree: branching >= 2, leaf size >= 1, leaves checked >= 1");
	if (vocabulary.size() == 0) throw std::invalid_argument("vocabulary tree of an empty vocabulary");
	std::vector<uint32_t> all(vocabulary.size());
	for (uint32_t w = 0; w < vocabulary.size(); w++) all[w] = w;
	build(all, seed);
}

int VocabularyTree::build(const std::vector<uint32_t>& words, uint64_t seed)
{
	const int id = int(m_nodes.size());
	m_nodes.emplace_back();
	if (words.size() <= size_t(m_leaf_size) || words.size() <= size_t(m_branching))
	{
		m_nodes[size_t(id)].words = words;
		return id;
	}
	const auto& centres = m_vocabulary.centres();
	DescriptorMatrix subset(Eigen::Index(words.size()), centres.cols());
	for (size_t i = 0; i < words.size(); i++) subset.row(Eigen::Index(i)) = centres.row(words[i]);
	const DescriptorMatrix centroids = kMeans(subset, uint32_t(m_branching), 15, 1e-3, seed + uint64_t(id));
	const Vocabulary groups(centroids, m_vocabulary.kind());
	const std::vector<uint32_t> group = groups.quantise(subset);
	std::vector<std::vector<uint32_t>> parts(static_cast<size_t>(m_branching));
	for (size_t i = 0; i < words.size(); i++) parts[group[i]].push_back(words[i]);
	// A split that leaves one group with everything would recurse forever.
	for (const auto& p : parts)
		if (p.size() == words.size())
		{
			m_nodes[size_t(id)].words = words;
			return id;
		}
	std::vector<int> children;
	DescriptorMatrix kept(0, centres.cols());
	for (int g = 0; g < m_branching; g++)
	{
		if (parts[size_t(g)].empty()) continue;
		const int child = build(parts[size_t(g)], seed);
		children.push_back(child);
		kept.conservativeResize(kept.rows() + 1, kept.cols());
		kept.row(kept.rows() - 1) = centroids.row(g);
	}
	Node& node = m_nodes[size_t(id)];
	node.children = children;
	node.centroids = kept;
	node.centroid_norms = kept.rowwise().squaredNorm();
	return id;
}

uint32_t VocabularyTree::nearestInLeaf(const Node& leaf, const float* x, float& best) const
{
	const auto& centres = m_vocabulary.centres();
	const Eigen::Map<const Eigen::RowVectorXf> v(x, centres.cols());
	uint32_t best_word = leaf.words.front();
	for (uint32_t w : leaf.words)
	{
		const float d = (centres.row(w) - v).squaredNorm();
		if (d < best)
		{
			best = d;
			best_word = w;
		}
	}
	return best_word;
}

std::vector<uint32_t> VocabularyTree::quantise(const DescriptorMatrix& descriptors) const
{
	if (descriptors.rows() > 0 && descriptors.cols() != m_vocabulary.centres().cols())
		throw std::invalid_argument("descriptors of another length than the vocabulary's");
	std::vector<uint32_t> out(size_t(descriptors.rows()));
#pragma omp parallel
	{
		// Branches not taken, nearest first: (|c|^2 - 2 x.c, node).
		using Branch = std::pair<float, int>;
		std::vector<Branch> remembered;
#pragma omp for schedule(dynamic, 64)
		for (Eigen::Index i = 0; i < descriptors.rows(); i++)
		{
			const Eigen::RowVectorXf x = descriptors.row(i);
			remembered.clear();
			remembered.push_back({0.0f, 0});
			float best = std::numeric_limits<float>::infinity();
			uint32_t word = 0;
			for (int leaves = 0; leaves < m_leaves_checked && !remembered.empty(); leaves++)
			{
				std::pop_heap(remembered.begin(), remembered.end(), std::greater<Branch>());
				int node = remembered.back().second;
				remembered.pop_back();
				while (!m_nodes[size_t(node)].children.empty())
				{
					const Node& n = m_nodes[size_t(node)];
					const Eigen::VectorXf scores = n.centroid_norms - 2.0f * (n.centroids * x.transpose());
					Eigen::Index first;
					scores.minCoeff(&first);
					for (Eigen::Index c = 0; c < scores.size(); c++)
					{
						if (c == first) continue;
						remembered.push_back({scores[c], n.children[size_t(c)]});
						std::push_heap(remembered.begin(), remembered.end(), std::greater<Branch>());
					}
					node = n.children[size_t(first)];
				}
				const float before = best;
				const uint32_t w = nearestInLeaf(m_nodes[size_t(node)], x.data(), best);
				if (leaves == 0 || best < before) word = w;
			}
			out[size_t(i)] = word;
		}
	}
	return out;
}

WordIds VocabularyTree::appearance(const DescriptorMatrix& descriptors) const
{
	WordIds z = quantise(descriptors);
	normaliseAppearanceVector(z);
	return z;
}

}  // namespace placerec
