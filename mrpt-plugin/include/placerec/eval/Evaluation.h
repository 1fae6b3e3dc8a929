/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/Trajectory.h>
#include <placerec/eval/EvaluationOptions.h>
#include <placerec/eval/RunFolder.h>
#include <placerec/pipeline/LoopDetectionOptions.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** An accepted loop of one column, judged against the ground truth. */
struct JudgedLoop
{
	size_t query_frame = 0, match_frame = 0;
	double probability = 0;
	bool known = false;	 ///< both frames have a ground-truth pose
	bool true_place = false;  ///< within true_distance_m
	bool correct_transform = false;	 ///< true place and transform within the limits
	bool reverse = false;  ///< true place, headings differ by > reverse_angle_deg
	double distance_m = 0, translation_error_m = 0, rotation_error_deg = 0;
};

/** One column of the paper's tables (a stream, OR, AND, or the run's own
 * fused loops) at EvaluationOptions::loop_threshold. */
struct ColumnEvaluation
{
	std::string name;
	std::vector<JudgedLoop> loops;	///< accepted loops, by query frame
	size_t true_positives = 0, false_positives = 0, unknown = 0;
	size_t correct_transforms = 0, wrong_transforms = 0, reverse_true_positives = 0;
	/** Query frames with a revisit available, and those of them with a
	 * true-positive loop. */
	size_t revisit_queries = 0, recalled_queries = 0;
	double precision() const;  ///< 1 when nothing was accepted
	double recall() const;	///< 0 when no revisit was available
};

/** A point of a precision-recall curve: the counts at one threshold. */
struct CurvePoint
{
	double threshold = 0;
	size_t positives = 0, true_positives = 0, recalled_queries = 0;
	double precision = 1, recall = 0;
	double f1() const { return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0; }
};

/** Precision and recall as the FAB-MAP probability threshold falls: one
 * point at each distinct probability, highest threshold first. */
struct PrCurve
{
	std::string name;  ///< e.g. "video, FAB-MAP only"
	std::vector<CurvePoint> points;
	/** The largest recall among points without a false positive (0 if none). */
	double recallAtFullPrecision() const;
	double maxF1() const;
};

/** How a revisit query was driven relative to the earlier visit of its
 * place (the nearest earlier frame outside the exclusion window). */
enum class RevisitDirection
{
	Same,	 ///< headings within EvaluationOptions::reverse_angle_deg
	Reverse	 ///< headings further apart: the place seen the other way
};
const char* revisitDirectionName(RevisitDirection d);

/** Where one stream loses recall on the revisit queries driven one way:
 * each count is of those queries, and each stage needs a true place. */
struct RecallBreakdown
{
	std::string stream;
	RevisitDirection direction = RevisitDirection::Same;
	size_t revisit_queries = 0;
	size_t best_candidate_true = 0;	 ///< FAB-MAP's best candidate
	size_t top_k_true = 0;	///< among its best breakdown_top_k candidates
	size_t tentative_true = 0;	///< a tentative loop (loops.csv, at loop_threshold)
	size_t accepted_true = 0;	///< an accepted loop
};

struct Evaluation
{
	EvaluationOptions options;
	/** Per frame (frames.csv order): its ground-truth pose, when known. */
	std::vector<std::optional<mrpt::math::TPose3D>> truth;
	/** Query frames with a revisit available, and how each was driven. */
	std::vector<size_t> revisit_queries;
	std::vector<RevisitDirection> revisit_directions;
	/** Per stream, same direction then reverse. */
	std::vector<RecallBreakdown> breakdown;
	/** The streams, then "OR", "AND", and "run" (the run's fused loops, as
	 * its fusion setting made them). */
	std::vector<ColumnEvaluation> columns;
	/** Per stream: FAB-MAP's best candidate alone (from candidates.csv,
	 * when present), and with verification (from loops.csv, at the run's
	 * threshold and above); then OR and AND with verification. */
	std::vector<PrCurve> curves;

	const ColumnEvaluation* column(const std::string& name) const;
	/** Revisit queries that the OR column did not recall. */
	std::vector<size_t> missedRevisits() const;
};

/** Judges a run against the ground truth. OR and AND are recomputed from
 * the streams' rows of loops.csv with the detector's own fusion
 * (fuseStreamLoops with `fusion`'s rules; a row's scan check is read back
 * from its reason), so one run evaluates every fusion. Frames whose time the ground truth does not cover
 * (gaps over 1 s) count nowhere. */
Evaluation evaluateRun(
	const RunFolder& run, const Trajectory& ground_truth, const EvaluationOptions& options,
	const LoopDetectionOptions& fusion = {});

}  // namespace placerec
