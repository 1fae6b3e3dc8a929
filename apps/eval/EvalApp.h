/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/eval/Evaluation.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** placerec-eval: judges a placerec-detect run against ground truth and
 * writes eval.json, table.md (the paper's layout), pr_curve.png,
 * trajectory_eval.png and transform_error_{m,deg}.png; with --thresholds,
 * threshold_sweep.md, the table's OR and AND columns at each threshold
 * (from one run made at the lowest of them). */
class EvalApp
{
   public:
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

	/** The last run()'s evaluation at the main threshold, for tests. */
	const Evaluation& evaluation() const { return m_evaluation; }

   private:
	std::string m_run_dir, m_ground_truth, m_out_dir, m_config;
	EvaluationOptions m_options;
	LoopDetectionOptions m_fusion;
	std::vector<double> m_sweep;
	Evaluation m_evaluation;
};

}  // namespace placerec
