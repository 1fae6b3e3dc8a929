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
//
// Words seen at most places (the common end of a Zipf vocabulary) would make
// the longest posting lists. Such a word is kept as its complement: the
// places that have NOT seen it, plus the merged places that have (whose
// values differ). A query then adds the word's correction to every place
// at once and takes it back from the complement, so the work per word is
// min(places with, places without).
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

/** A word switches to its complement above this share of the places, and
 * back below the mirror share; not before the map has this many places. */
constexpr double kComplementAbove = 0.52;
constexpr uint32_t kMinPlacesForComplement = 64;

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
		: m_terms(std::move(terms)),
		  m_postings(m_terms->vocabularySize()),
		  m_exceptions(m_terms->vocabularySize()),
		  m_complement(m_terms->vocabularySize(), 0)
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
			if (!m_complement[w]) append(m_postings[w], makePosting(j, 1, false));
			s += m_d00_single[w];
		}
		// Complement words the place lacks list it.
		std::vector<uint32_t> back_to_normal;
		for (uint32_t q : m_complement_words)
		{
			if (std::binary_search(z.begin(), z.end(), q)) continue;
			append(m_postings[q], makePosting(j, 0, false));
			if (m_postings[q].size() > kComplementAbove * (j + 1)) back_to_normal.push_back(q);
		}
		m_observations.push_back(1);
		m_s.push_back(s);
		for (uint32_t q : back_to_normal) toNormal(q);
		if (places() >= kMinPlacesForComplement)
			for (uint32_t w : z)
				if (!m_complement[w] && m_postings[w].size() > kComplementAbove * places()) toComplement(w);
		return j;
	}

	void mergeIntoPlace(uint32_t j, const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		if (j >= places()) throw std::out_of_range("no such place");
		if (m_observations[j] < 0xFFFF) m_observations[j]++;
		for (uint32_t w : z)
		{
			if (m_complement[w])
			{
				// Seen now: off the complement, onto the merged exceptions.
				auto& lacking = m_postings[w];
				auto it = find(lacking, j);
				const bool lacked = it != lacking.end() && postingPlace(*it) == j;
				if (lacked) lacking.erase(it);
				auto& exc = m_exceptions[w];
				auto e = find(exc, j);
				if (e != exc.end() && postingPlace(*e) == j)
					*e = makePosting(j, postingCount(*e) + 1, true);
				else
					exc.insert(e, makePosting(j, lacked ? 1 : 2, true));
				continue;
			}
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
			uint32_t m;
			if (m_complement[w])
			{
				auto& lacking = m_postings[w];
				auto it = find(lacking, j);
				if (it != lacking.end() && postingPlace(*it) == j) continue;
				// A merged place keeps every word it has among the exceptions.
				auto& exc = m_exceptions[w];
				auto e = find(exc, j);
				if (e == exc.end() || postingPlace(*e) != j) e = exc.insert(e, makePosting(j, 1, true));
				m = postingCount(*e);
			}
			else
			{
				auto& post = m_postings[w];
				auto it = find(post, j);
				if (it == post.end() || postingPlace(*it) != j) continue;
				*it |= kMergedFlag;
				m = postingCount(*it);
			}
			s += t.term(w, 0, 0, t.placeValue(w, m, m_observations[j])) - m_t0[w][0];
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
			// A complement word's correction goes to every place at once.
			if (m_complement[q]) base += m_corr1[q][ab];
		}
		const uint32_t N = places();
		out.resize(N);
		for (uint32_t j = 0; j < N; j++) out[j] = base + m_s[j];
		for (uint32_t q : query.active)
		{
			const int a = query.dense[q], b = t.parentValue(q, query.dense), ab = a * 2 + b;
			const double single = m_corr1[q][ab];
			if (ab == 0) continue;	// the correction is zero by construction
			if (m_complement[q])
			{
				for (uint32_t e : m_postings[q]) out[postingPlace(e)] -= single;
				for (uint32_t e : m_exceptions[q])
				{
					const uint32_t j = postingPlace(e);
					out[j] += mergedCorrection(q, a, b, e, m_observations[j]) - single;
				}
				continue;
			}
			auto add = [&](uint32_t e) {
				const uint32_t j = postingPlace(e);
				out[j] += (e & kMergedFlag) ? mergedCorrection(q, a, b, e, m_observations[j]) : single;
			};
			// The hot loop of a query: four postings at a time, one test for
			// merged places (rare) among them.
			const uint32_t* p = m_postings[q].data();
			const size_t n = m_postings[q].size();
			size_t i = 0;
			for (; i + 4 <= n; i += 4)
			{
				const uint32_t e0 = p[i], e1 = p[i + 1], e2 = p[i + 2], e3 = p[i + 3];
				if (((e0 | e1 | e2 | e3) & kMergedFlag) == 0)
				{
					out[e0 >> 8] += single;
					out[e1 >> 8] += single;
					out[e2 >> 8] += single;
					out[e3 >> 8] += single;
				}
				else
					for (size_t k = 0; k < 4; k++) add(p[i + k]);
			}
			for (; i < n; i++) add(p[i]);
		}
	}

	uint32_t places() const override { return uint32_t(m_observations.size()); }

	size_t memoryBytes() const override
	{
		size_t bytes = 0;
		for (const auto& p : m_postings) bytes += p.capacity() * sizeof(uint32_t);
		for (const auto& p : m_exceptions) bytes += p.capacity() * sizeof(uint32_t);
		bytes += (m_postings.capacity() + m_exceptions.capacity()) * sizeof(m_postings[0]);
		bytes += m_complement.capacity() + m_complement_words.capacity() * sizeof(uint32_t);
		bytes += m_observations.capacity() * sizeof(uint16_t) + m_s.capacity() * sizeof(double);
		return bytes;
	}

   private:
	/** The correction of word q at a merged place (posting e, n
	 * observations) for query values a (word) and b (parent). */
	double mergedCorrection(uint32_t q, int a, int b, uint32_t e, uint32_t n) const
	{
		const auto& t = *m_terms;
		const double e1 = t.placeValue(q, postingCount(e), n);
		return (t.term(q, a, b, e1) - m_t0[q][a * 2 + b]) - (t.term(q, 0, 0, e1) - m_t0[q][0]);
	}

	/** The posting of place j in a posting list, or where it would go. */
	static std::vector<uint32_t>::iterator find(std::vector<uint32_t>& post, uint32_t j)
	{
		return std::lower_bound(post.begin(), post.end(), j << 8);
	}

	/** Postings of word q -> the places lacking it + merged exceptions. */
	void toComplement(uint32_t q)
	{
		std::vector<uint32_t> lacking, exceptions;
		size_t k = 0;
		const auto& post = m_postings[q];
		for (uint32_t j = 0; j < places(); j++)
		{
			if (k < post.size() && postingPlace(post[k]) == j)
			{
				if (post[k] & kMergedFlag) exceptions.push_back(post[k]);
				k++;
			}
			else
				lacking.push_back(makePosting(j, 0, false));
		}
		m_postings[q] = std::move(lacking);
		m_exceptions[q] = std::move(exceptions);
		m_complement[q] = 1;
		m_complement_words.insert(
			std::lower_bound(m_complement_words.begin(), m_complement_words.end(), q), q);
	}

	/** The inverse of toComplement(). */
	void toNormal(uint32_t q)
	{
		std::vector<uint32_t> post;
		const auto& lacking = m_postings[q];
		const auto& exc = m_exceptions[q];
		size_t k = 0, x = 0;
		for (uint32_t j = 0; j < places(); j++)
		{
			if (k < lacking.size() && postingPlace(lacking[k]) == j)
			{
				k++;
				continue;
			}
			if (x < exc.size() && postingPlace(exc[x]) == j)
				post.push_back(exc[x++]);
			else
				post.push_back(makePosting(j, 1, false));
		}
		m_postings[q] = std::move(post);
		m_exceptions[q].clear();
		m_exceptions[q].shrink_to_fit();
		m_complement[q] = 0;
		m_complement_words.erase(std::find(m_complement_words.begin(), m_complement_words.end(), q));
	}

	std::shared_ptr<const FabMapTerms> m_terms;
	/** Per word, sorted by place: the places that saw it or, for a
	 * complement word, the places that did not. */
	std::vector<std::vector<uint32_t>> m_postings;
	/** Per complement word: merged places that saw it. */
	std::vector<std::vector<uint32_t>> m_exceptions;
	std::vector<uint8_t> m_complement;
	std::vector<uint32_t> m_complement_words;  ///< sorted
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
