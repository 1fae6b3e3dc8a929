/* Multi-sensor place recognition (placerec). */
#include "FabMapStage.h"

#include "LoopTables.h"

#include <mrpt/core/format.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/obs/CObservationAppearance.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>

namespace placerec
{
namespace
{
struct Record
{
	double t;
	WordIds words;
	size_t entry;
	std::string vocabulary_id;
	uint32_t vocabulary_size;
};

/** The frame nearest `t` within `max_dt`, or -1. */
long nearestFrame(const std::vector<double>& times, double t, double max_dt)
{
	const auto it = std::lower_bound(times.begin(), times.end(), t);
	long best = -1;
	double best_dt = max_dt;
	for (auto c : {it, it == times.begin() ? it : it - 1})
		if (c != times.end() && std::abs(*c - t) <= best_dt)
		{
			best_dt = std::abs(*c - t);
			best = long(c - times.begin());
		}
	return best;
}

}  // namespace

FabMapStage::FabMapStage(std::vector<Stream> streams, double max_time_difference_s)
	: m_streams(std::move(streams)), m_max_dt_s(max_time_difference_s)
{
}

std::vector<FabMapStreamSummary> FabMapStage::run(
	const std::string& rawlog, const std::vector<double>& frame_times, const std::string& csv_path, bool quiet) const
{
	// Appearance records per stream, in time order.
	std::map<std::string, std::vector<Record>> records;
	{
		// The drive's reader has already reported a break in this rawlog:
		// the records before it are the drive.
		RawlogReader reader(rawlog, OnRawlogBreak::EndThere);
		ProgressBar progress("placerec-detect: appearance records");
		RawlogItem item;
		while (reader.next(item))
		{
			const auto* a = dynamic_cast<const CObservationAppearance*>(item.observation.get());
			if (!a) continue;
			records[a->stream].push_back(
				{mrpt::Clock::toDouble(a->timestamp), a->word_ids, item.entry_index, a->vocabulary_id,
				 a->vocabulary_size});
			if (!quiet) progress.update(reader.progress());
		}
		if (!quiet) progress.finish();
	}

	std::vector<FabMapStreamSummary> summaries;
	writeTextFileAtomically(csv_path, [&](std::ostream& csv) {
		csv << kCandidatesHeader;
		for (const auto& stream : m_streams)
		{
			FabMapStreamSummary sum;
			sum.stream = stream.name;
			FabMap fabmap(stream.model, stream.options, FabMapVariant::InvertedIndex2);
			std::vector<size_t> place_frame, candidate_frames;	// the frame that created each place
			auto& recs = records[stream.name];
			if (stream.computed)
			{
				recs.clear();
				for (const auto& fa : *stream.computed)
					recs.push_back({fa.timestamp_s, fa.words, 0, stream.computed_vocabulary_id,
									stream.model->vocabularySize()});
			}
			std::stable_sort(recs.begin(), recs.end(), [](const Record& a, const Record& b) { return a.t < b.t; });
			for (const auto& r : recs)
			{
				const long frame = nearestFrame(frame_times, r.t, m_max_dt_s);
				if (frame < 0)
				{
					sum.unmatched_records++;
					continue;
				}
				const auto& model = *stream.model;
				if (r.vocabulary_size != model.vocabularySize() ||
					(!model.vocabulary_id.empty() && r.vocabulary_id != model.vocabulary_id))
					throw InputError(
						rawlog, "entry " + std::to_string(r.entry) + " (" + stream.name + "): appearance of vocabulary '" +
									r.vocabulary_id + "' (" + std::to_string(r.vocabulary_size) +
									" words) but the FAB-MAP model is for '" + model.vocabulary_id + "' (" +
									std::to_string(model.vocabularySize()) + " words)");
				FabMapStep step;
				try
				{
					step = fabmap.process(r.words);
				}
				catch (const std::invalid_argument& e)
				{
					throw InputError(rawlog, "entry " + std::to_string(r.entry) + " (" + stream.name + "): " + e.what());
				}
				if (step.update == PlaceUpdate::AddedNewPlace) place_frame.push_back(size_t(frame));
				sum.queries++;
				const size_t hypotheses = stream.hypotheses.hypotheses(step.query).size();
				if (hypotheses) sum.tentative_loops++;
				candidate_frames.clear();
				for (const auto& c : step.query.candidates) candidate_frames.push_back(place_frame.at(c.place));
				writeCandidateRows(
					csv, stream.name, size_t(frame), r.t, step, candidate_frames, hypotheses);
			}
			sum.places = fabmap.places();
			summaries.push_back(sum);
		}
	});
	return summaries;
}

}  // namespace placerec
