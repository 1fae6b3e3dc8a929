/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/FabMapTerms.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace placerec
{
FabMapTerms::FabMapTerms(const ChowLiuTree& tree, double p_true_positive, double p_false_positive)
	: m_tree(tree), m_tp(p_true_positive), m_fp(p_false_positive)
{
	m_tree.validate();
	if (m_tree.child_offsets.size() != m_tree.parent.size() + 1) m_tree.buildChildren();
	if (!(m_fp < m_tp)) throw std::invalid_argument("detector false positive rate must be below its true positive rate");
	const uint32_t V = m_tree.vocabularySize();
	m_prior.resize(V);
	m_absent.resize(V);
	m_cond.resize(V);
	const auto& T = m_tree;
	for (uint32_t q = 0; q < V; q++)
	{
		// p(z=1) = tp p(e=1) + fp (1 - p(e=1)), solved for p(e=1).
		m_prior[q] = std::clamp((T.p_present[q] - m_fp) / (m_tp - m_fp), 1e-6, 1.0 - 1e-6);
		m_absent[q] = placeValue(q, 0, 1);

		// p(z_q = a | e = s): the detector model.
		const double pz_e[2][2] = {{1 - m_fp, 1 - m_tp}, {m_fp, m_tp}};  // [a][s]
		const int32_t p = T.parent[q];
		for (int b = 0; b < 2; b++)
		{
			// p(z_p = b | z_q = a) from the training joint p(z_q, z_p).
			double pzp_zq[2];
			if (p < 0)
				pzp_zq[0] = pzp_zq[1] = 1.0;
			else
			{
				const double pp = T.p_present[p];
				const double q_given[2] = {T.p_present_given_parent_absent[q], T.p_present_given_parent_present[q]};
				for (int a = 0; a < 2; a++)
				{
					auto joint = [&](int zp) {
						const double pq = a ? q_given[zp] : 1 - q_given[zp];
						return pq * (zp ? pp : 1 - pp);
					};
					pzp_zq[a] = joint(b) / (joint(0) + joint(1));
				}
			}
			for (int s = 0; s < 2; s++)
			{
				const double norm = pzp_zq[0] * pz_e[0][s] + pzp_zq[1] * pz_e[1][s];
				for (int a = 0; a < 2; a++) m_cond[q][a * 4 + b * 2 + s] = pzp_zq[a] * pz_e[a][s] / norm;
			}
		}
	}
	m_mean_field_all_absent = 0;
	for (uint32_t q = 0; q < V; q++) m_mean_field_all_absent += term(q, 0, 0, m_prior[q]);
}

double FabMapTerms::placeValue(uint32_t q, uint32_t m, uint32_t n) const
{
	// Recursive Bayes over n independent detections, in log space.
	const double lp1 = std::log(m_prior[q]) + m * std::log(m_tp) + (n - m) * std::log1p(-m_tp);
	const double lp0 = std::log1p(-m_prior[q]) + m * std::log(m_fp) + (n - m) * std::log1p(-m_fp);
	return 1.0 / (1.0 + std::exp(lp0 - lp1));
}

FabMapTerms::Query FabMapTerms::prepare(const WordIds& z) const
{
	checkAppearanceVector(z, vocabularySize());
	const uint32_t V = vocabularySize();
	Query q;
	q.z = z;
	q.dense.assign(V, 0);
	// Active words marked in a dense array and collected by one scan, eight
	// at a time, in word order: cheaper than sorting and deduplicating the
	// ~600 words of a frame (a sixth of a 1,000-place query's time).
	std::vector<uint8_t> active(V + 7, 0);
	for (uint32_t w : z)
	{
		q.dense[w] = 1;
		active[w] = 1;
		for (uint32_t k = m_tree.child_offsets[w]; k < m_tree.child_offsets[w + 1]; k++)
			active[m_tree.child_words[k]] = 1;
	}
	q.active.reserve(3 * z.size());
	for (uint32_t w0 = 0; w0 < V; w0 += 8)
	{
		uint64_t eight;
		std::memcpy(&eight, active.data() + w0, sizeof eight);
		if (eight == 0) continue;
		for (uint32_t w = w0; w < std::min(w0 + 8, V); w++)
			if (active[w]) q.active.push_back(w);
	}
	return q;
}

double FabMapTerms::meanFieldLogLikelihood(const Query& query) const
{
	double ll = m_mean_field_all_absent;
	for (uint32_t q : query.active)
		ll += term(q, query.dense[q], parentValue(q, query.dense), m_prior[q]) - term(q, 0, 0, m_prior[q]);
	return ll;
}

}  // namespace placerec
