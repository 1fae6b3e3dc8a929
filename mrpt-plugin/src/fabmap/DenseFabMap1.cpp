/* Multi-sensor place recognition (placerec). */
// FAB-MAP 1.0, dense: the reference oracle for small maps.
#include <placerec/fabmap/PlaceLikelihoods.h>

#include <stdexcept>

namespace placerec
{
namespace
{
class DenseFabMap1 : public PlaceLikelihoods
{
   public:
	explicit DenseFabMap1(std::shared_ptr<const FabMapTerms> terms) : m_terms(std::move(terms)) {}

	uint32_t addPlace(const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		m_seen.emplace_back(m_terms->vocabularySize(), 0);
		m_observations.push_back(1);
		for (uint32_t w : z) m_seen.back()[w] = 1;
		return places() - 1;
	}

	void mergeIntoPlace(uint32_t place, const WordIds& z) override
	{
		checkAppearanceVector(z, m_terms->vocabularySize());
		if (place >= places()) throw std::out_of_range("no such place");
		m_observations[place]++;
		for (uint32_t w : z) m_seen[place][w]++;
	}

	void logLikelihoods(const FabMapTerms::Query& query, std::vector<double>& out) const override
	{
		const auto& t = *m_terms;
		out.assign(places(), 0.0);
		for (uint32_t j = 0; j < places(); j++)
		{
			double ll = 0;
			for (uint32_t q = 0; q < t.vocabularySize(); q++)
			{
				const uint32_t m = m_seen[j][q];
				const double e1 = m ? t.placeValue(q, m, m_observations[j]) : t.absentValue(q);
				ll += t.term(q, query.dense[q], t.parentValue(q, query.dense), e1);
			}
			out[j] = ll;
		}
	}

	uint32_t places() const override { return uint32_t(m_seen.size()); }
	size_t memoryBytes() const override
	{
		return m_seen.size() * m_terms->vocabularySize() * sizeof(uint16_t) + m_observations.size() * 4;
	}

   private:
	std::shared_ptr<const FabMapTerms> m_terms;
	std::vector<std::vector<uint16_t>> m_seen;	///< [place][word]: observations with the word
	std::vector<uint32_t> m_observations;
};
}  // namespace

std::unique_ptr<PlaceLikelihoods> makeDenseFabMap1(std::shared_ptr<const FabMapTerms> terms)
{
	return std::make_unique<DenseFabMap1>(std::move(terms));
}

}  // namespace placerec
