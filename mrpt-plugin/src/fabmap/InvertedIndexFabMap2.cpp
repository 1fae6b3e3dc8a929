/* Multi-sensor place recognition (placerec). */
// FAB-MAP 2.0: the likelihood of every place from an inverted index
// (Cummins and Newman, "Appearance-only SLAM at large scale with FAB-MAP
// 2.0", IJRR 2011, section 4).
//
// With place models that differ only in the words each place has seen,
//   log p(Z | L_j) = B(Z) + S_j + sum_{q active, q seen at j} c_q(z_q, z_p; j)
// where B(Z) = sum_q term(q, z_q, z_p, absent) is the same for every place,
// S_j = sum_{q seen at j} [term(q, 0, 0, e_jq) - term(q, 0, 0, absent)] is
// kept per place, and the correction c_q replaces the all-absent difference
// by the query's for the active words (present, or child of one present).
// Every other word contributes exactly its all-absent difference, which S_j
// already holds: the sum is exact, no word is dropped.
#include <placerec/fabmap/PlaceLikelihoods.h>

#include <algorithm>
#include <stdexcept>

namespace placerec
{
namespace
{
/** Posting: place index in the high 24 bits; bit 7 marks a place seen more
 * than once (merged), whose value must be computed; bits 0-6 count the
 * observations of the place that saw the word (saturated at 127). The hot
 * loop then reads nothing but the posting for single-observation places. */
constexpr uint32_t kMaxPlaces = 1u << 24;
constexpr uint32_t kMergedFlag = 0x80;
inline uint32_t postingPlace(uint32_t e) { return e >> 8; }
inline uint32_t postingCount(uint32_t e) { return e & 0x7F; }
inline uint32_t makePosting(uint32_t place, uint32_t m, bool merged)
{
	return (place << 8) | (merged ? kMergedFlag : 0) | std::min<uint32_t>(m, 0x7F);
}

/** Appends with 1.5x growth: postings are the index's memory, and doubling
 * would leave a quarter of it empty on average. */
void append(std::vector<uint32_t>& v, uint32_t e)
{
	if (v.size() == v.capacity()) v.reserve(v.size() + v.size() / 2 + 4);
	v.push_back(e);
}

class InvertedIndexFabMap2 : public PlaceLikelihoods
{
   public:
	explicit InvertedIndexFabMap2(std::shared_ptr<const FabMapTerms> terms)
		: m_terms(std::move(terms)), m_postings(m_terms->vocabularySize())
	{
		const auto& t = *m_terms;
		const uint32_t V = t.vocabularySize();
		m_t0.resize(V);
		m_corr1.resize(V);
		m_d00_single.resize(V);
		m_all_absent = 0;
		for (uint32_t q = 0; q < V; q++)
		{
			const double single = t.placeValue(q, 1, 1);
			for (int ab = 0; ab < 4; ab++) m_t0[q][ab] = t.term(q, ab >> 1, ab & 1, t.absentValue(q));
			m_d00_single[q] = t.term(q, 0, 0, single) - m_t0[q][0];
			for (int ab = 0; ab < 4; ab++)
				m_corr1[q][ab] = (t.term(q, ab >> 1, ab & 1, single) - m_t0[q][ab]) - m_d00_single[q];
			m_all_absent += m_t0[q][0];
		}
	}

	uint32_t addPlace(const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		if (places() >= kMaxPlaces) throw std::length_error("FAB-MAP 2.0 index is full (16,777,216 places)");
		const uint32_t j = places();
		double s = 0;
		for (uint32_t w : z)
		{
			append(m_postings[w], makePosting(j, 1, false));
			s += m_d00_single[w];
		}
		m_observations.push_back(1);
		m_s.push_back(s);
		return j;
	}

	void mergeIntoPlace(uint32_t j, const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		if (j >= places()) throw std::out_of_range("no such place");
		if (m_observations[j] < 0xFFFF) m_observations[j]++;
		for (uint32_t w : z)
		{
			auto& post = m_postings[w];
			auto it = find(post, j);
			if (it != post.end() && postingPlace(*it) == j)
				*it = makePosting(j, postingCount(*it) + 1, true);
			else
				post.insert(it, makePosting(j, 1, true));
		}
		// Every word the place has seen changes value with its number of
		// observations: find them all (a binary search per word: merges
		// are rare, and not storing word lists keeps places small).
		const auto& t = *m_terms;
		double s = 0;
		for (uint32_t w = 0; w < t.vocabularySize(); w++)
		{
			auto& post = m_postings[w];
			auto it = find(post, j);
			if (it == post.end() || postingPlace(*it) != j) continue;
			*it |= kMergedFlag;
			s += t.term(w, 0, 0, t.placeValue(w, postingCount(*it), m_observations[j])) - m_t0[w][0];
		}
		m_s[j] = s;
	}

	void logLikelihoods(const FabMapTerms::Query& query, std::vector<double>& out) const override
	{
		const auto& t = *m_terms;
		double base = m_all_absent;
		for (uint32_t q : query.active)
		{
			const int ab = query.dense[q] * 2 + t.parentValue(q, query.dense);
			base += m_t0[q][ab] - m_t0[q][0];
		}
		const uint32_t N = places();
		out.resize(N);
		for (uint32_t j = 0; j < N; j++) out[j] = base + m_s[j];
		for (uint32_t q : query.active)
		{
			const int a = query.dense[q], b = t.parentValue(q, query.dense), ab = a * 2 + b;
			const double single = m_corr1[q][ab];
			if (ab == 0) continue;	// the correction is zero by construction
			for (uint32_t e : m_postings[q])
			{
				const uint32_t j = postingPlace(e);
				if (!(e & kMergedFlag))
					out[j] += single;
				else
				{
					const double e1 = t.placeValue(q, postingCount(e), m_observations[j]);
					out[j] += (t.term(q, a, b, e1) - m_t0[q][ab]) - (t.term(q, 0, 0, e1) - m_t0[q][0]);
				}
			}
		}
	}

	uint32_t places() const override { return uint32_t(m_observations.size()); }

	size_t memoryBytes() const override
	{
		size_t bytes = 0;
		for (const auto& p : m_postings) bytes += p.capacity() * sizeof(uint32_t);
		bytes += m_postings.capacity() * sizeof(m_postings[0]);
		bytes += m_observations.capacity() * sizeof(uint16_t) + m_s.capacity() * sizeof(double);
		return bytes;
	}

   private:
	/** The posting of place j in a posting list, or where it would go. */
	static std::vector<uint32_t>::iterator find(std::vector<uint32_t>& post, uint32_t j)
	{
		return std::lower_bound(post.begin(), post.end(), j << 8);
	}

	std::shared_ptr<const FabMapTerms> m_terms;
	std::vector<std::vector<uint32_t>> m_postings;	///< per word, sorted by place
	std::vector<uint16_t> m_observations;  ///< per place
	std::vector<double> m_s;  ///< per place: S_j
	std::vector<std::array<double, 4>> m_t0, m_corr1;
	std::vector<double> m_d00_single;
	double m_all_absent = 0;
};
}  // namespace

std::unique_ptr<PlaceLikelihoods> makeInvertedIndexFabMap2(std::shared_ptr<const FabMapTerms> terms)
{
	return std::make_unique<InvertedIndexFabMap2>(std::move(terms));
}

}  // namespace placerec
