/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/eval/Evaluation.h>

#include <string>
#include <vector>

namespace placerec
{
/** The paper's table layout in Markdown: rows true positives, false
 * positives (then wrong transforms, reverse, recall, precision); columns
 * the streams, OR and AND. */
std::string evaluationTable(const Evaluation& e);

/** Where recall is lost, per stream and direction: the revisit queries
 * and how many had a true place as FAB-MAP's best candidate, among its
 * best k, as a tentative loop and as an accepted loop (Markdown). */
std::string recallBreakdownTable(const Evaluation& e);

/** One row per evaluation (each at its options' loop_threshold): the
 * table's columns as "true / false, recall". */
std::string thresholdSweepTable(const std::vector<Evaluation>& evaluations);

/** eval.json: the options, every column's counts and each curve's points,
 * recall at 100% precision and maximum F1. */
void writeEvaluationJson(const std::string& path, const Evaluation& e, const std::string& run_dir,
						 const std::string& ground_truth);

/** pr_curve.png: every curve, recall on x, precision on y. */
void writePrCurvePlot(const std::string& path, const Evaluation& e, const std::string& title);

/** trajectory_eval.png: the ground-truth track with true loops (red),
 * false loops (magenta) and missed revisits (orange) of the OR column. */
void writeEvaluationTrajectoryPlot(const std::string& path, const Evaluation& e, const std::string& title);

/** transform_error.png: histograms of the translation and rotation errors
 * of the true loops, per stream and OR (one chart each, side by side). */
void writeTransformErrorPlots(const std::string& path_translation, const std::string& path_rotation,
							  const Evaluation& e);

}  // namespace placerec
