/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMap.h>
#include <placerec/fabmap/LoopHypothesisRule.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** What the FAB-MAP stage did for one stream. */
struct FabMapStreamSummary
{
	std::string stream;
	size_t queries = 0, places = 0, tentative_loops = 0, unmatched_records = 0;
};

/** placerec-detect's FAB-MAP stage: runs one FabMap per stream over the
 * drive's appearance vectors (computed from the frames, or the
 * CObservationAppearance records of the rawlog, each assigned to the frame
 * nearest in time) and writes every
 * query's candidates, so that later stages and precision-recall curves can
 * use all of them, not only those above the threshold.
 *
 * candidates.csv, one row per candidate (rank 1 = best; a query with no
 * candidate has one row of rank 0):
 *   stream,frame,timestamp_s,update,place,new_place_probability,rank,
 *   candidate_place,candidate_frame,probability,log_likelihood,tentative_loop
 * where `update` is added / merged / repeat, `place` the place the frame
 * belongs to afterwards, and `tentative_loop` is 1 on the candidates that
 * are a tentative loop's hypotheses (LoopHypothesisRule). */
class FabMapStage
{
   public:
	/** A frame's appearance computed from its raw data (the lidar stream's
	 * VD-LSD words), used instead of the rawlog's records for its stream. */
	struct FrameAppearance
	{
		size_t frame;
		double timestamp_s;
		WordIds words;
	};

	struct Stream
	{
		std::string name;  ///< "video" or "lidar"
		std::shared_ptr<const FabMapModel> model;
		/** Set: the stream's appearance comes from these, of this vocabulary. */
		std::optional<std::vector<FrameAppearance>> computed;
		std::string computed_vocabulary_id;
		/** Which candidates are a tentative loop's hypotheses. */
		LoopHypothesisRule hypotheses;
		/** Reporting at least the hypotheses' cap
		 * (LoopDetectionOptions::reportingHypotheses). */
		FabMapOptions options;
	};

	FabMapStage(std::vector<Stream> streams, double max_time_difference_s);

	/** Reads the rawlog's appearance records and writes `csv_path`
	 * atomically. `frame_times`: the frames' timestamps, in order. */
	std::vector<FabMapStreamSummary> run(
		const std::string& rawlog, const std::vector<double>& frame_times, const std::string& csv_path,
		bool quiet) const;

   private:
	std::vector<Stream> m_streams;
	double m_max_dt_s;
};

}  // namespace placerec
