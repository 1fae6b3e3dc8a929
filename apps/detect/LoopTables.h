/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/pipeline/LoopDetector.h>

#include <fstream>
#include <string>

namespace placerec
{
/** loops.csv, one row per tentative loop (a stream's, then the fused one):
 *   query_frame,match_frame,query_time,match_time,stream,probability,
 *   inliers,accepted,reason,x,y,z,roll_deg,pitch_deg,yaw_deg,hypotheses,
 *   hypothesis_rank,scan_check
 * the pose being T_match_query (CPose3D's yaw, pitch, roll), probability
 * the hypotheses' summed posterior, hypothesis_rank the chosen one's rank
 * among FAB-MAP's candidates and scan_check what the scans said of it
 * (kLoopsCsvHeader, RunFolder.h). Rows are
 * flushed as loops are found into loops.csv.partial, renamed by commit():
 * a run killed or failed part way leaves the loops it found in the
 * .partial file (removed when it found none) and an earlier run's
 * loops.csv untouched. */
class LoopsCsv
{
   public:
	/** `path`: the final loops.csv (its .partial beside it). Throws
	 * std::runtime_error naming the file when it cannot be created. */
	explicit LoopsCsv(const std::string& path);
	~LoopsCsv();
	/** `time_of(frame)`: a frame's timestamp. */
	void add(const FrameResult& frame, const std::vector<double>& frame_times);
	/** Closes the file and renames it to `final_path` (a StagedFolder's
	 * loops.csv, which its commit() then moves beside the rest). */
	void commit(const std::string& final_path);

   private:
	void row(size_t query, size_t match, const std::vector<double>& times, const std::string& stream,
			 double probability, size_t inliers, bool accepted, const std::string& reason,
			 const mrpt::math::TPose3D& pose, size_t hypotheses, size_t rank, ScanCheck scan);

	std::string m_partial;
	std::ofstream m_out;
	size_t m_rows = 0;
	bool m_committed = false;
};

/** candidates.csv, one row per candidate of each query of each stream
 * (rank 1 = best; a query with no candidate has one row of rank 0):
 *   stream,frame,timestamp_s,update,place,new_place_probability,rank,
 *   candidate_place,candidate_frame,probability,log_likelihood,tentative_loop
 * (the format FabMapStage writes). Written under a temporary name. */
class CandidatesCsv
{
   public:
	explicit CandidatesCsv(std::string path);
	~CandidatesCsv();
	void add(const FrameResult& frame);
	void commit();

   private:
	std::string m_path, m_tmp;
	std::ofstream m_out;
	bool m_committed = false;
};

/** "added", "merged" or "repeat". */
const char* placeUpdateName(PlaceUpdate u);

/** candidates.csv's header line (with its newline). */
extern const char* const kCandidatesHeader;
/** The candidates.csv rows of one query of `stream` at `frame`: one per
 * candidate, `candidate_frames[k]` the frame that created candidate k's
 * place (a query without candidates: one row of rank 0); the first
 * `hypotheses` candidates are marked as a tentative loop's hypotheses. */
void writeCandidateRows(
	std::ostream& out, const std::string& stream, size_t frame, double timestamp_s, const FabMapStep& step,
	const std::vector<size_t>& candidate_frames, size_t hypotheses);

}  // namespace placerec
