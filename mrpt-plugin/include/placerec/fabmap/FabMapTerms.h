/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/AppearanceVector.h>
#include <placerec/fabmap/ChowLiuTree.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace placerec
{
/** The per-word terms of FAB-MAP's Chow-Liu likelihood, shared by the dense
 * (1.0) and inverted-index (2.0) implementations so both compute exactly
 * the same model.
 *
 * Likelihood of an observation Z at place L (Cummins and Newman 2008,
 * eq. 13, with each word conditioned on its tree parent p):
 *   log p(Z | L) = sum_q log sum_{s in {0,1}} p(z_q | e_q = s, z_p) p(e_q = s | L)
 * where, with z_p independent of the scene element e_q given z_q,
 *   p(z_q | e_q, z_p) = p(z_p | z_q) p(z_q | e_q) / sum_z' p(z_p | z') p(z' | e_q),
 * p(z_p | z_q) from the tree's training statistics and p(z_q | e_q) the
 * detector model. The root word has no parent: p(z_r | e_r) directly.
 *
 * Place model p(e_q = 1 | L): the recursive Bayes update of the word's
 * prior over the place's n observations, m of which saw the word. As in
 * FAB-MAP 2.0, a word never seen at a place takes the value of one negative
 * observation (m = 0, n = 1) whatever n is, so that places differ only
 * through the words they have seen. */
class FabMapTerms
{
   public:
	FabMapTerms(const ChowLiuTree& tree, double p_true_positive, double p_false_positive);

	uint32_t vocabularySize() const { return uint32_t(m_prior.size()); }
	const ChowLiuTree& tree() const { return m_tree; }

	/** p(e_q = 1) from the word's marginal and the detector model. */
	double prior(uint32_t q) const { return m_prior[q]; }
	/** p(e_q = 1 | L) after n observations of L, m of them with word q. */
	double placeValue(uint32_t q, uint32_t m, uint32_t n) const;
	/** p(e_q = 1 | L) of a word the place has never seen. */
	double absentValue(uint32_t q) const { return m_absent[q]; }

	/** log sum_s p(z_q = a | e_q = s, z_p = b) p(e_q = s | L), with
	 * e1 = p(e_q = 1 | L). */
	double term(uint32_t q, int a, int b, double e1) const
	{
		const auto& c = m_cond[q];
		return std::log(e1 * c[a * 4 + b * 2 + 1] + (1.0 - e1) * c[a * 4 + b * 2 + 0]);
	}

	/** The query's value of q's parent (0 for the root). */
	int parentValue(uint32_t q, const std::vector<uint8_t>& z_dense) const
	{
		const int32_t p = m_tree.parent[q];
		return p < 0 ? 0 : z_dense[p];
	}

	/** A query made ready for scoring: the words as a dense 0/1 array, and
	 * the active words, whose term differs from the all-absent case (those
	 * present and their children; sorted, unique). */
	struct Query
	{
		WordIds z;
		std::vector<uint8_t> dense;
		std::vector<uint32_t> active;
	};
	/** Throws std::invalid_argument for an invalid appearance vector. */
	Query prepare(const WordIds& z) const;

	/** log p(Z | mean-field place), the average place whose words have their
	 * prior probabilities (FAB-MAP 1.0's mean-field new-place model). */
	double meanFieldLogLikelihood(const Query& query) const;

   private:
	ChowLiuTree m_tree;
	double m_tp, m_fp;
	std::vector<double> m_prior, m_absent;
	/** cond[q][a*4 + b*2 + s] = p(z_q = a | e_q = s, z_p = b). */
	std::vector<std::array<double, 8>> m_cond;
	double m_mean_field_all_absent = 0;	 ///< sum_q term(q, 0, 0, prior)
};

}  // namespace placerec
