/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <placerec/verify/ScanCheck.h>

#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** One row of a run's frames.csv. */
struct RunFrame
{
	size_t frame = 0;
	double timestamp_s = 0;
};

/** loops.csv's header (without its newline): the detector writes it, the
 * evaluator and the viewer read it. */
extern const char* const kLoopsCsvHeader;

/** One row of loops.csv: a stream's tentative loop and its verification,
 * or (stream "fused") a loop the run handed to SLAM. */
struct RunLoop
{
	size_t query_frame = 0, match_frame = 0;
	double query_time_s = 0, match_time_s = 0;
	std::string stream;
	double probability = 0;
	size_t inliers = 0;
	bool accepted = false;
	std::string reason;
	mrpt::math::TPose3D T_match_query;
	/** The hypotheses the stream verified, the chosen one's rank (0 on a
	 * fused row) and what the scans said of it. */
	size_t hypotheses = 0, hypothesis_rank = 0;
	ScanCheck scan_check = ScanCheck::NotRun;
};

/** One row of candidates.csv: a candidate place of a stream's query (rank
 * 1 is FAB-MAP's best; rank 0: the query had no candidate). */
struct RunCandidate
{
	std::string stream;
	size_t frame = 0;
	double timestamp_s = 0;
	size_t rank = 0;
	std::optional<size_t> candidate_frame;
	double probability = 0;
};

/** The files of a `placerec-detect` output folder that the evaluator and
 * the viewer read. */
struct RunFolder
{
	std::string dir;
	std::vector<RunFrame> frames;
	std::vector<RunLoop> loops;
	std::vector<RunCandidate> candidates;
	/** From report.json, empty when the report does not name them. */
	std::string rawlog, ground_truth, config;

	/** The streams that have rows in loops.csv or candidates.csv, "fused"
	 * excluded, in order of first appearance. */
	std::vector<std::string> streams() const;
};

/** Reads DIR/frames.csv and DIR/loops.csv (required), DIR/candidates.csv
 * and DIR/report.json (optional). Throws InputError naming the file (and
 * line) for a folder that is not a run, a missing required file, a wrong
 * header, a truncated or malformed row. */
RunFolder readRunFolder(const std::string& dir);

}  // namespace placerec
