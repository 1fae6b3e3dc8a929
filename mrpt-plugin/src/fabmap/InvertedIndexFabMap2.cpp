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
// - Within a block, a word seen at more than half of its places is kept as
//   its complement (the places that did not see it): the query adds its
//   correction to the whole block and takes it back there, so the work per
//   word and block is min(places with, places without). The open block
//   decides which words are complements as it grows (at 8, 16, 32, 64
//   places and every 128), so young maps, and the 1,000 new-place samples,
//   which never fill a block, get the same saving (10,000 places: 1,808 of
//   them and all the samples are in open blocks).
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

/** The local indices in [0, n) missing from the sorted `locals`. */
std::vector<uint16_t> complementOf(const std::vector<uint16_t>& locals, uint32_t n)
{
	std::vector<uint16_t> out;
	out.reserve(n - std::min<size_t>(n, locals.size()));
	size_t k = 0;
	for (uint32_t i = 0; i < n; i++)
	{
		if (k < locals.size() && locals[k] == i)
			k++;
		else
			out.push_back(uint16_t(i));
	}
	return out;
}

/** One bit per word. */
struct WordBits
{
	std::vector<uint64_t> bits;
	void reset(uint32_t words) { bits.assign((words + 63) / 64, 0); }
	bool test(uint32_t q) const { return (bits[q >> 6] >> (q & 63)) & 1; }
	void flip(uint32_t q) { bits[q >> 6] ^= uint64_t(1) << (q & 63); }
	void set(uint32_t q) { bits[q >> 6] |= uint64_t(1) << (q & 63); }
};

/** Open block sizes at which its complement words are chosen again. */
bool isComplementReviewPoint(uint32_t places_in_block)
{
	return places_in_block == 8 || places_in_block == 16 || places_in_block == 32 || places_in_block == 64 ||
		places_in_block % 128 == 0;
}

/** A full block of places, immutable. */
struct SealedBlock
{
	std::vector<uint32_t> start;  ///< per word: its postings are locals[start[q], start[q+1])
	WordBits complement;  ///< per word: postings are the places lacking it
	std::vector<uint16_t> locals;  ///< local indices of places in the block, sorted per word

	bool isComplement(uint32_t q) const { return complement.test(q); }
	const uint16_t* begin(uint32_t q) const { return locals.data() + start[q]; }
	const uint16_t* end(uint32_t q) const { return locals.data() + start[q + 1]; }
};

/** Words ahead whose postings a query prefetches. */
constexpr size_t kPrefetchAhead = 4;

/** What a query needs of an active word, in one cache line: its
 * contribution to every place's all-absent sum, and its correction at a
 * single-observation place that saw it, for each query case (z_q, z_p) as
 * index 2 z_q + z_p. Active words are spread over the vocabulary, so each
 * costs a cache miss; one line instead of two tables halves them. */
struct alignas(64) WordQueryTerms
{
	std::array<double, 4> absent_delta;	 ///< term(q, a, b, absent) - term(q, 0, 0, absent)
	std::array<double, 4> single;  ///< correction at a single-observation place
};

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

/** Every segment's postings added to the block's likelihoods `o`. One
 * word's postings in one block are short (~240 bytes): too short for the
 * hardware prefetcher, so those of the words a few ahead are requested
 * while this one's are added (3.1 instead of 4.4 ms a query at 100,000
 * places). */
void addSegments(double* o, const std::vector<Segment>& segments)
{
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
		m_open_complement.reset(V);
		m_exceptions.resize(V);
		m_has_exceptions.reset(V);
		m_t00.resize(V);
		m_query_terms.resize(V);
		m_d00_single.resize(V);
		m_all_absent = 0;
		for (uint32_t q = 0; q < V; q++)
		{
			const double single = t.placeValue(q, 1, 1);
			std::array<double, 4> t0;
			for (int ab = 0; ab < 4; ab++) t0[ab] = t.term(q, ab >> 1, ab & 1, t.absentValue(q));
			m_t00[q] = t0[0];
			m_d00_single[q] = t.term(q, 0, 0, single) - t0[0];
			for (int ab = 0; ab < 4; ab++)
			{
				m_query_terms[q].absent_delta[ab] = t0[ab] - t0[0];
				m_query_terms[q].single[ab] = (t.term(q, ab >> 1, ab & 1, single) - t0[ab]) - m_d00_single[q];
			}
			m_all_absent += t0[0];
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
			if (!m_open_complement.test(w)) append(m_open[w], uint16_t(local));
			s += m_d00_single[w];
		}
		// Complement words record the place where it lacks them (both
		// lists sorted: one merge).
		size_t k = 0;
		for (uint32_t w : m_open_complement_words)
		{
			while (k < z.size() && z[k] < w) k++;
			if (k == z.size() || z[k] != w) append(m_open[w], uint16_t(local));
		}
		m_observations.push_back(1);
		m_s.push_back(s);
		if (local + 1 == m_block_places)
			sealOpenBlock();
		else if (isComplementReviewPoint(local + 1))
			reviewOpenComplements(local + 1);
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
			{
				exc.insert(e, makeException(j, 1, false));
				m_has_exceptions.set(w);
			}
		}
		// Every word the place has seen changes value with its number of
		// observations (a binary search per word: merges are rare, and not
		// storing word lists keeps places small).
		const auto& t = *m_terms;
		double s = 0;
		for (uint32_t w = 0; w < t.vocabularySize(); w++)
		{
			if (!m_has_exceptions.test(w)) continue;
			const auto& exc = m_exceptions[w];
			const auto e = findException(exc, j);
			if (e == exc.end() || exceptionPlace(*e) != j) continue;
			s += t.term(w, 0, 0, t.placeValue(w, exceptionCount(*e), m_observations[j])) - m_t00[w];
		}
		m_s[j] = s;
	}

	void logLikelihoods(const FabMapTerms::Query& query, std::vector<double>& out) const override
	{
		const auto& t = *m_terms;
		double base = m_all_absent, open_complements = 0;
		std::vector<ActiveTerm> active;
		std::vector<Segment> open_segments;
		active.reserve(query.active.size());
		open_segments.reserve(query.active.size());
		// The words' terms and open-block postings are spread over tables
		// of the vocabulary's size: all looked up in this one pass, so that
		// their cache misses overlap.
		for (uint32_t q : query.active)
		{
			const int a = query.dense[q], b = t.parentValue(q, query.dense), ab = a * 2 + b;
			const WordQueryTerms& terms = m_query_terms[q];
			base += terms.absent_delta[ab];
			if (ab == 0) continue;	// no correction, by construction
			const double single = terms.single[ab];
			active.push_back({q, a, b, single});
			const auto& open = m_open[q];
			const bool complement = m_open_complement.test(q);
			open_segments.push_back({open.data(), open.data() + open.size(), complement ? -single : single});
			if (complement) open_complements += single;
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
			addSegments(o, segments);
		}
		const size_t first_open = m_sealed.size() * size_t(B);
		for (size_t j = first_open; j < places(); j++) out[j] = base + open_complements + m_s[j];
		addSegments(out.data() + first_open, open_segments);
		for (const ActiveTerm& w : active)
		{
			if (!m_has_exceptions.test(w.q)) continue;
			for (uint32_t e : m_exceptions[w.q])
			{
				const uint32_t j = exceptionPlace(e);
				out[j] += mergedCorrection(w, e, m_observations[j]) - ((e & kFirstFlag) ? w.single : 0.0);
			}
		}
	}

	uint32_t places() const override { return uint32_t(m_observations.size()); }

	size_t memoryBytes() const override
	{
		size_t bytes = 0;
		for (const auto& b : m_sealed)
			bytes += b.start.capacity() * sizeof(uint32_t) + b.complement.bits.capacity() * sizeof(uint64_t) +
				b.locals.capacity() * sizeof(uint16_t);
		for (const auto& g : m_open) bytes += g.capacity() * sizeof(uint16_t);
		bytes += m_open_complement.bits.capacity() * sizeof(uint64_t) +
			m_open_complement_words.capacity() * sizeof(uint32_t);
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
		return t.term(w.q, w.a, w.b, e1) - t.term(w.q, 0, 0, e1) - m_query_terms[w.q].absent_delta[w.a * 2 + w.b];
	}

	void insertException(uint32_t w, uint32_t entry)
	{
		auto& exc = m_exceptions[w];
		exc.insert(findException(exc, exceptionPlace(entry)), entry);
		m_has_exceptions.set(w);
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
			else if (hasPosting(m_open[w].data(), m_open[w].data() + m_open[w].size(), local) !=
					 m_open_complement.test(w))
				words.push_back(w);
		}
		return words;
	}

	/** Each word of the open block (n places) kept as its postings or as
	 * their complement, whichever is shorter. */
	void reviewOpenComplements(uint32_t n)
	{
		const uint32_t V = m_terms->vocabularySize();
		m_open_complement_words.clear();
		for (uint32_t w = 0; w < V; w++)
		{
			auto& locals = m_open[w];
			const bool complement = m_open_complement.test(w);
			const size_t with = complement ? n - locals.size() : locals.size();
			if ((with * 2 > n) != complement)
			{
				locals = complementOf(locals, n);
				m_open_complement.flip(w);
			}
			if (m_open_complement.test(w)) m_open_complement_words.push_back(w);
		}
	}

	/** The open block's postings -> a sealed block; the open block empties. */
	void sealOpenBlock()
	{
		const uint32_t V = m_terms->vocabularySize(), B = m_block_places;
		reviewOpenComplements(B);
		SealedBlock block;
		block.start.resize(V + 1);
		size_t total = 0;
		for (const auto& g : m_open) total += g.size();
		block.locals.reserve(total);
		for (uint32_t w = 0; w < V; w++)
		{
			block.start[w] = uint32_t(block.locals.size());
			block.locals.insert(block.locals.end(), m_open[w].begin(), m_open[w].end());
			m_open[w].clear();
		}
		block.start[V] = uint32_t(block.locals.size());
		block.locals.shrink_to_fit();
		block.complement = m_open_complement;
		m_sealed.push_back(std::move(block));
		m_open_complement.reset(V);
		m_open_complement_words.clear();
	}

	std::shared_ptr<const FabMapTerms> m_terms;
	uint32_t m_block_places;
	std::vector<SealedBlock> m_sealed;
	/** The open (last, not yet full) block: per word, the local indices of
	 * the places that saw it, or of those that did not (complement). */
	std::vector<std::vector<uint16_t>> m_open;
	WordBits m_open_complement;
	std::vector<uint32_t> m_open_complement_words;	///< sorted
	/** Per word, sorted by place: merged places that have seen it. */
	std::vector<std::vector<uint32_t>> m_exceptions;
	std::vector<uint16_t> m_observations;  ///< per place
	std::vector<double> m_s;  ///< per place: S_j
	WordBits m_has_exceptions;	///< words with exceptions: most have none, and a query skips them
	std::vector<double> m_t00;	///< per word: term(q, 0, 0, absent)
	std::vector<WordQueryTerms> m_query_terms;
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
