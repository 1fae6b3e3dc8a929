/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/FabMap.h>
#include <placerec/fabmap/NewPlaceLikelihood.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>

namespace placerec
{
namespace
{
std::unique_ptr<PlaceLikelihoods> makePlaces(FabMapVariant variant, std::shared_ptr<const FabMapTerms> terms)
{
	return variant == FabMapVariant::Dense1 ? makeDenseFabMap1(std::move(terms))
											: makeInvertedIndexFabMap2(std::move(terms));
}
}  // namespace

FabMap::FabMap(std::shared_ptr<const FabMapModel> model, const FabMapOptions& options, FabMapVariant variant)
	: m_model(std::move(model)), m_options(options)
{
	if (!m_model) throw std::invalid_argument("FabMap needs a model");
	m_terms = std::make_shared<FabMapTerms>(
		m_model->tree, options.detector_true_positive, options.detector_false_positive);
	m_places = makePlaces(variant, m_terms);
	if (options.new_place_model != NewPlaceModel::MeanField)
	{
		if (m_model->new_place_samples.empty())
			throw std::invalid_argument(
				"new_place_model = sampling, sampling_lognormal or sampling_tail, but the model holds no new-place samples");
		m_samples = makePlaces(variant, m_terms);
		for (const auto& s : m_model->new_place_samples) m_samples->addPlace(s);
	}
}

FabMapQuery FabMap::query(const WordIds& z) const
{
	const FabMapTerms::Query q = m_terms->prepare(z);
	FabMapQuery out;
	const uint32_t N = places();
	out.places_in_map = N;
	// Candidates: all places but the most recent ones.
	const uint32_t excluded = std::min<uint32_t>(N, uint32_t(m_options.exclude_recent_places));
	const uint32_t eligible = N - excluded;
	out.eligible_places = eligible;

	if (m_samples)
	{
		std::vector<double> ll;
		m_samples->logLikelihoods(q, ll);
		switch (m_options.new_place_model)
		{
			case NewPlaceModel::SampledLogNormal:
				out.new_place_log_likelihood = sampledLogNormalLogLikelihood(ll);
				break;
			case NewPlaceModel::SampledTail:
				out.new_place_log_likelihood = sampledTailLogLikelihood(ll, eligible, m_options.new_place_tail_margin);
				break;
			default:
				out.new_place_log_likelihood = sampledMeanLogLikelihood(ll);
		}
	}
	else
		out.new_place_log_likelihood = m_terms->meanFieldLogLikelihood(q);
	if (eligible == 0) return out;	// only a new place is possible

	std::vector<double> ll;
	m_places->logLikelihoods(q, ll);

	// Prior over eligible places: uniform, or partly the previous posterior
	// spread over its neighbours.
	const int spread = m_options.motion_spread_places;
	const bool motion = spread > 0 && !m_previous_posterior.empty();
	std::vector<double> prior;
	if (motion)
	{
		prior.assign(eligible, 1.0 / eligible);
		std::vector<double> prefix(N + 1, 0.0);
		for (uint32_t i = 0; i < N; i++)
			prefix[i + 1] = prefix[i] + (i < m_previous_posterior.size() ? m_previous_posterior[i] : 0.0);
		std::vector<double> moved(eligible);
		double total = 0;
		for (uint32_t j = 0; j < eligible; j++)
		{
			const int64_t lo = std::max<int64_t>(0, int64_t(j) - spread);
			const int64_t hi = std::min<int64_t>(N, int64_t(j) + spread + 1);
			moved[j] = (prefix[hi] - prefix[lo]) / (2 * spread + 1);
			total += moved[j];
		}
		if (total > 0)
			for (uint32_t j = 0; j < eligible; j++)
				prior[j] = (1 - m_options.motion_weight) / eligible + m_options.motion_weight * moved[j] / total;
	}

	// Posterior, normalised over eligible places and the new place, in two
	// passes over the map (large maps make this loop count): the log prior
	// is added in place and the maximum found, then the normaliser summed
	// and the best candidates kept in a small heap.
	const double log_existing = std::log1p(-m_options.new_place_prior);
	const double log_uniform = log_existing - std::log(double(eligible));
	auto logPrior = [&](uint32_t j) { return motion ? log_existing + std::log(prior[j]) : log_uniform; };
	const double log_post_new = out.new_place_log_likelihood + std::log(m_options.new_place_prior);
	double mx = log_post_new;
	for (uint32_t j = 0; j < eligible; j++)
	{
		ll[j] += motion ? logPrior(j) : log_uniform;
		mx = std::max(mx, ll[j]);
	}
	const size_t k = std::min<size_t>(eligible, size_t(m_options.top_candidates));
	using Entry = std::pair<double, uint32_t>;	// (log posterior, place)
	std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> best;  // min-heap of the top k
	double sum = std::exp(log_post_new - mx);
	// Terms more than 60 nats below the largest are skipped: each is below
	// e^-60 (1e-26) of it, so even a million of them change the sum by less
	// than 1e-20, while most places of a large map fall there and skipping
	// their exp() is what keeps a query fast.
	const double cutoff = mx - 60.0;
	for (uint32_t j = 0; j < eligible; j++)
	{
		const double lp = ll[j];
		if (lp > cutoff) sum += std::exp(lp - mx);
		if (best.size() < k)
			best.push({lp, j});
		else if (lp > best.top().first)
		{
			best.pop();
			best.push({lp, j});
		}
	}
	const double norm = mx + std::log(sum);
	out.new_place_probability = std::exp(log_post_new - norm);
	out.candidates.resize(best.size());
	for (size_t i = best.size(); i-- > 0; best.pop())
	{
		const auto [lp, j] = best.top();
		out.candidates[i] = {j, std::exp(lp - norm), lp - logPrior(j)};
	}
	return out;
}

FabMapStep FabMap::process(const WordIds& z, double distance_m)
{
	FabMapStep step;
	step.query = query(z);
	const auto loop = step.query.tentativeLoop(m_options.merge_threshold);
	const bool repeat = places() > 0 &&
		(jaccardSimilarity(z, m_last_place_words) > m_options.keyframe_max_similarity ||
		 distance_m < m_options.keyframe_min_distance_m);

	if (m_options.merge_revisits && loop)
	{
		mergeIntoPlace(loop->place, z);
		step.update = PlaceUpdate::MergedIntoPlace;
		step.place = loop->place;
	}
	else if (repeat)
	{
		step.update = PlaceUpdate::SkippedAsRepeat;
		step.place = places() - 1;
	}
	else
	{
		step.place = addPlace(z);
		step.update = PlaceUpdate::AddedNewPlace;
	}

	// The posterior this frame leaves behind, for the motion prior: the
	// candidates' mass where it was, the new-place mass on the place the
	// frame now belongs to.
	if (m_options.motion_spread_places == 0) return step;
	m_previous_posterior.assign(places(), 0.0);
	for (const auto& c : step.query.candidates) m_previous_posterior[c.place] += c.probability;
	m_previous_posterior[step.place] += step.query.new_place_probability;
	return step;
}

uint32_t FabMap::addPlace(const WordIds& z)
{
	const uint32_t j = m_places->addPlace(z);
	m_last_place_words = z;
	return j;
}

void FabMap::mergeIntoPlace(uint32_t place, const WordIds& z) { m_places->mergeIntoPlace(place, z); }

}  // namespace placerec
