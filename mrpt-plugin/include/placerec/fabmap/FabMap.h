/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMapModel.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/fabmap/FabMapQuery.h>
#include <placerec/fabmap/PlaceLikelihoods.h>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace placerec
{
/** Which likelihood computation a FabMap uses; both give the same numbers. */
enum class FabMapVariant
{
	Dense1,			 ///< FAB-MAP 1.0, dense: the oracle for small maps
	InvertedIndex2	 ///< FAB-MAP 2.0, inverted index: large maps
};

/** What process() did with the frame. */
enum class PlaceUpdate
{
	AddedNewPlace,
	MergedIntoPlace,  ///< a confident revisit, merged into the place's model
	SkippedAsRepeat	  ///< too like the last place (keyframe rule): not added
};

struct FabMapStep
{
	FabMapQuery query;
	PlaceUpdate update = PlaceUpdate::AddedNewPlace;
	/** The place the frame now belongs to. */
	uint32_t place = 0;
};

/** FAB-MAP's Bayesian filter over places for one sensor stream: for each
 * frame, p(L_j | Z^k) for every place in the map and for a new place, in
 * log space (Cummins and Newman 2008, eq. 3-5).
 *
 * Prior: `new_place_prior` for a new place; the rest over the map's places
 * (less the most recent `exclude_recent_places`), uniform or, with a motion
 * model, partly following the previous frame's posterior.
 * New place: from the likelihoods of the model's sampled training places
 * (their mean, or the mean a map of the current size would have; see
 * NewPlaceModel), or the mean-field place.
 * Repeated frames of one place (the paper's section V): process() adds a
 * frame as a new place only when it is not a repeat of the last place
 * (keyframe rule) and not a confident revisit to merge. */
class FabMap
{
   public:
	FabMap(std::shared_ptr<const FabMapModel> model, const FabMapOptions& options, FabMapVariant variant);

	/** The posterior for `z`, without changing the map. Throws
	 * std::invalid_argument for a word id outside the vocabulary. */
	FabMapQuery query(const WordIds& z) const;

	/** Query, then add / merge / skip as the options say. `distance_m`: how
	 * far the vehicle is from the last place added (odometry), for the
	 * keyframe distance rule. */
	FabMapStep process(const WordIds& z, double distance_m = std::numeric_limits<double>::infinity());

	uint32_t addPlace(const WordIds& z);
	void mergeIntoPlace(uint32_t place, const WordIds& z);

	uint32_t places() const { return m_places->places(); }
	size_t indexMemoryBytes() const { return m_places->memoryBytes(); }
	const FabMapOptions& options() const { return m_options; }

   private:
	std::shared_ptr<const FabMapModel> m_model;
	FabMapOptions m_options;
	std::shared_ptr<const FabMapTerms> m_terms;
	std::unique_ptr<PlaceLikelihoods> m_places, m_samples;
	WordIds m_last_place_words;
	/** Posterior over places after the last step, for the motion prior. */
	std::vector<double> m_previous_posterior;
};

}  // namespace placerec
