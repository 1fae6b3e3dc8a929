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
// Layout, chosen for large maps (100,000 places: a query adds ~6 million
// corrections; measured with placerec_bench_fabmap):
// - Places are grouped in blocks of `block_places` (4,096). A query works
//   block by block, so the block's likelihoods (32 KB) stay in the L1 cache
//   while every active word adds to them, instead of word by word across
//   the whole map, where the likelihoods live in L2.
// - A full block is sealed: its postings (the block's places that saw each
//   word, in word order) become one array of 16-bit local indices, half
//   of 32-bit place ids: less memory per place and less to read per query.
//   Byte gaps would halve it again, but decoding them costs more
//   instructions per posting than the memory saves (6.2 against 4.4 ms a
//   query; one flat 32-bit list per word: 5.2 - 6.4 ms).
// - Within a sealed block, a word seen at more than half of its places is
//   kept as its complement (the places that did not see it): the query
//   adds its correction to the whole block and takes it back there, so the
//   work per word and block is min(places with, places without).
// - Postings record a place's first observation only and never change.
//   A place observed again (merged) keeps every word it has seen, with
//   counts, in per-word exception lists; the query adds to it the
//   difference between its own correction and the first observation's.
#include <placerec/fabmap/PlaceLikelihoods.h>

#include <algorithm>
#include <stdexcept>

namespace placerec
{
namespace
{
/** Exception entry: place in the high 24 bits; bit 7 set when the place's
 * first observation saw the word (its postings then give it the
 * single-observation correction); bits 0-6 count the observations that saw
 * the word (saturated at 127). */
constexpr uint32_t kMaxPlaces = 1u << 24;
constexpr uint32_t kFirstFlag = 0x80;
inline uint32_t exceptionPlace(uint32_t e) { return e >> 8; }
inline uint32_t exceptionCount(uint32_t e) { return e & 0x7F; }
inline uint32_t makeException(uint32_t place, uint32_t m, bool first)
{
	return (place << 8) | (first ? kFirstFlag : 0) | std::min<uint32_t>(m, 0x7F);
}
/** Place j's entry in a word's (sorted) exceptions, or where it would go. */
template <class Exceptions>
auto findException(Exceptions& exceptions, uint32_t j)
{
	return std::lower_bound(exceptions.begin(), exceptions.end(), j << 8);
}

/** Appends with 1.5x growth: postings are the index's memory, and doubling
 * would leave a quarter of it empty on average. */
void append(std::vector<uint16_t>& v, uint16_t local)
{
	if (v.size() == v.capacity()) v.reserve(v.size() + v.size() / 2 + 8);
	v.push_back(local);
}

/** o[i] += add for every local index i in [p, end): the hot loop of a
 * query, four postings at a time. */
inline void addToPostings(double* o, const uint16_t* p, const uint16_t* end, double add)
{
	for (; p + 4 <= end; p += 4)
	{
		const uint32_t i0 = p[0], i1 = p[1], i2 = p[2], i3 = p[3];
		o[i0] += add;
		o[i1] += add;
		o[i2] += add;
		o[i3] += add;
	}
	for (; p < end; p++) o[*p] += add;
}

bool hasPosting(const uint16_t* p, const uint16_t* end, uint32_t local) { return std::binary_search(p, end, local); }

/** A full block of places, immutable. */
struct SealedBlock
{
	std::vector<uint32_t> start;  ///< per word: its postings are locals[start[q], start[q+1])
	std::vector<uint64_t> complement;  ///< per word, one bit: postings are the places lacking it
	std::vector<uint16_t> locals;  ///< local indices of places in the block, sorted per word

	bool isComplement(uint32_t q) const { return (complement[q >> 6] >> (q & 63)) & 1; }
	const uint16_t* begin(uint32_t q) const { return locals.data() + start[q]; }
	const uint16_t* end(uint32_t q) const { return locals.data() + start[q + 1]; }
};

/** Words ahead whose postings a query prefetches. */
constexpr size_t kPrefetchAhead = 4;

/** An active word of a query with a non-zero correction. */
struct ActiveTerm
{
	uint32_t q;
	int a, b;
	double single;	///< the correction at a single-observation place
};

/** The postings of an active word in one block, and what each adds. */
struct Segment
{
	const uint16_t *begin, *end;
	double add;
};

class InvertedIndexFabMap2 : public PlaceLikelihoods
{
   public:
	InvertedIndexFabMap2(std::shared_ptr<const FabMapTerms> terms, uint32_t block_places)
		: m_terms(std::move(terms)), m_block_places(block_places)
	{
		if (block_places < 1 || block_places > 32768)
			throw std::invalid_argument("FAB-MAP 2.0 block size must be 1 to 32,768 places");
		const auto& t = *m_terms;
		const uint32_t V = t.vocabularySize();
		m_open.resize(V);
		m_exceptions.resize(V);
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
		const uint32_t local = j % m_block_places;
		double s = 0;
		for (uint32_t w : z)
		{
			append(m_open[w], uint16_t(local));
			s += m_d00_single[w];
		}
		m_observations.push_back(1);
		m_s.push_back(s);
		if (local + 1 == m_block_places) sealOpenBlock();
		return j;
	}

	void mergeIntoPlace(uint32_t j, const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		if (j >= places()) throw std::out_of_range("no such place");
		// First merge: the first observation's words join the exceptions.
		if (m_observations[j] == 1)
			for (uint32_t w : firstObservationWords(j)) insertException(w, makeException(j, 1, true));
		if (m_observations[j] < 0xFFFF) m_observations[j]++;
		for (uint32_t w : z)
		{
			auto& exc = m_exceptions[w];
			auto e = findException(exc, j);
			if (e != exc.end() && exceptionPlace(*e) == j)
				*e = makeException(j, exceptionCount(*e) + 1, *e & kFirstFlag);
			else
				exc.insert(e, makeException(j, 1, false));
		}
		// Every word the place has seen changes value with its number of
		// observations (a binary search per word: merges are rare, and not
		// storing word lists keeps places small).
		const auto& t = *m_terms;
		double s = 0;
		for (uint32_t w = 0; w < t.vocabularySize(); w++)
		{
			const auto& exc = m_exceptions[w];
			const auto e = findException(exc, j);
			if (e == exc.end() || exceptionPlace(*e) != j) continue;
			s += t.term(w, 0, 0, t.placeValue(w, exceptionCount(*e), m_observations[j])) - m_t0[w][0];
		}
		m_s[j] = s;
	}

	void logLikelihoods(const FabMapTerms::Query& query, std::vector<double>& out) const override
	{
		const auto& t = *m_terms;
		double base = m_all_absent;
		std::vector<ActiveTerm> active;
		active.reserve(query.active.size());
		for (uint32_t q : query.active)
		{
			const int a = query.dense[q], b = t.parentValue(q, query.dense), ab = a * 2 + b;
			base += m_t0[q][ab] - m_t0[q][0];
			if (ab != 0) active.push_back({q, a, b, m_corr1[q][ab]});  // else zero by construction
		}
		out.resize(places());
		const uint32_t B = m_block_places;
		std::vector<Segment> segments(active.size());
		for (size_t k = 0; k < m_sealed.size(); k++)
		{
			// First the block's postings of every active word (their start
			// offsets are spread over the block's table: looked up in one
			// pass, many loads in flight), and the complement words'
			// corrections, which go to the whole block.
			const SealedBlock& block = m_sealed[k];
			double whole_block = base;
			for (size_t i = 0; i < active.size(); i++)
			{
				const ActiveTerm& w = active[i];
				const bool complement = block.isComplement(w.q);
				segments[i] = {block.begin(w.q), block.end(w.q), complement ? -w.single : w.single};
				if (complement) whole_block += w.single;
			}
			double* o = out.data() + k * B;
			const double* s = m_s.data() + k * B;
			for (uint32_t i = 0; i < B; i++) o[i] = whole_block + s[i];
			// One word's postings in one block are short (~240 bytes): too
			// short for the hardware prefetcher, so ask for those of the
			// words a few ahead while adding this one's (3.1 instead of
			// 4.4 ms a query at 100,000 places).
			const size_t n = segments.size();
			for (size_t i = 0; i < n; i++)
			{
				if (i + kPrefetchAhead < n)
				{
					const Segment& next = segments[i + kPrefetchAhead];
					for (const uint16_t* p = next.begin; p < next.end; p += 32) __builtin_prefetch(p);
				}
				addToPostings(o, segments[i].begin, segments[i].end, segments[i].add);
			}
		}
		const size_t first_open = m_sealed.size() * size_t(B);
		double* o = out.data() + first_open;
		for (size_t j = first_open; j < places(); j++) out[j] = base + m_s[j];
		for (const ActiveTerm& w : active)
		{
			const auto& open = m_open[w.q];
			addToPostings(o, open.data(), open.data() + open.size(), w.single);
		}
		for (const ActiveTerm& w : active)
			for (uint32_t e : m_exceptions[w.q])
			{
				const uint32_t j = exceptionPlace(e);
				out[j] += mergedCorrection(w, e, m_observations[j]) - ((e & kFirstFlag) ? w.single : 0.0);
			}
	}

	uint32_t places() const override { return uint32_t(m_observations.size()); }

	size_t memoryBytes() const override
	{
		size_t bytes = 0;
		for (const auto& b : m_sealed)
			bytes += b.start.capacity() * sizeof(uint32_t) + b.complement.capacity() * sizeof(uint64_t) +
				b.locals.capacity() * sizeof(uint16_t);
		for (const auto& g : m_open) bytes += g.capacity() * sizeof(uint16_t);
		for (const auto& e : m_exceptions) bytes += e.capacity() * sizeof(uint32_t);
		bytes += m_sealed.capacity() * sizeof(SealedBlock) + m_open.capacity() * sizeof(m_open[0]) +
			m_exceptions.capacity() * sizeof(m_exceptions[0]);
		bytes += m_observations.capacity() * sizeof(uint16_t) + m_s.capacity() * sizeof(double);
		return bytes;
	}

   private:
	/** The correction of an active word at a merged place (exception e, n
	 * observations). */
	double mergedCorrection(const ActiveTerm& w, uint32_t e, uint32_t n) const
	{
		const auto& t = *m_terms;
		const double e1 = t.placeValue(w.q, exceptionCount(e), n);
		return (t.term(w.q, w.a, w.b, e1) - m_t0[w.q][w.a * 2 + w.b]) - (t.term(w.q, 0, 0, e1) - m_t0[w.q][0]);
	}

	void insertException(uint32_t w, uint32_t entry)
	{
		auto& exc = m_exceptions[w];
		exc.insert(findException(exc, exceptionPlace(entry)), entry);
	}

	/** The words of place j's first observation, read back from the
	 * postings (a scan of its block: done once, at its first merge). */
	WordIds firstObservationWords(uint32_t j) const
	{
		const uint32_t block = j / m_block_places, local = j % m_block_places;
		WordIds words;
		for (uint32_t w = 0; w < m_terms->vocabularySize(); w++)
		{
			if (block < m_sealed.size())
			{
				const SealedBlock& b = m_sealed[block];
				if (hasPosting(b.begin(w), b.end(w), local) != b.isComplement(w)) words.push_back(w);
			}
			else if (hasPosting(m_open[w].data(), m_open[w].data() + m_open[w].size(), local))
				words.push_back(w);
		}
		return words;
	}

	/** The open block's postings -> a sealed block; the open block empties. */
	void sealOpenBlock()
	{
		const uint32_t V = m_terms->vocabularySize(), B = m_block_places;
		SealedBlock block;
		block.start.resize(V + 1);
		block.complement.assign((V + 63) / 64, 0);
		size_t total = 0;
		for (const auto& g : m_open) total += g.size();
		block.locals.reserve(total);
		for (uint32_t w = 0; w < V; w++)
		{
			block.start[w] = uint32_t(block.locals.size());
			const auto& locals = m_open[w];
			if (locals.size() * 2 <= B)
				block.locals.insert(block.locals.end(), locals.begin(), locals.end());
			else
			{
				block.complement[w >> 6] |= uint64_t(1) << (w & 63);
				size_t k = 0;
				for (uint32_t i = 0; i < B; i++)
				{
					if (k < locals.size() && locals[k] == i)
						k++;
					else
						block.locals.push_back(uint16_t(i));
				}
			}
			m_open[w].clear();
		}
		block.start[V] = uint32_t(block.locals.size());
		block.locals.shrink_to_fit();
		m_sealed.push_back(std::move(block));
	}

	std::shared_ptr<const FabMapTerms> m_terms;
	uint32_t m_block_places;
	std::vector<SealedBlock> m_sealed;
	/** The open (last, not yet full) block: per word, the local indices of
	 * the places that saw it. */
	std::vector<std::vector<uint16_t>> m_open;
	/** Per word, sorted by place: merged places that have seen it. */
	std::vector<std::vector<uint32_t>> m_exceptions;
	std::vector<uint16_t> m_observations;  ///< per place
	std::vector<double> m_s;  ///< per place: S_j
	std::vector<std::array<double, 4>> m_t0, m_corr1;
	std::vector<double> m_d00_single;
	double m_all_absent = 0;
};
}  // namespace

std::unique_ptr<PlaceLikelihoods> makeInvertedIndexFabMap2(
	std::shared_ptr<const FabMapTerms> terms, uint32_t block_places)
{
	return std::make_unique<InvertedIndexFabMap2>(std::move(terms), block_places);
}

}  // namespace placerec
