/* Multi-sensor place recognition (placerec). */
#include "EvalApp.h"

#include <placerec/app/CommandLine.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/LoopDetectionOptions.h>

#include "EvalReport.h"

#include <cstdio>
#include <filesystem>
#include <ostream>

namespace placerec
{
namespace
{
namespace fs = std::filesystem;

const char* kUsage =
	"usage: placerec-eval --run DIR [--ground-truth GT.txt] [--out DIR2] [--config FILE.ini]\n"
	"                     [--threshold P] [--thresholds P1,P2,...]\n"
	"Judges the loops of a placerec-detect output folder against ground truth (TUM;\n"
	"default: the one the run used) and writes into DIR2 (default DIR): eval.json,\n"
	"table.md, pr_curve.png, trajectory_eval.png, transform_error_m.png,\n"
	"transform_error_deg.png, and with --thresholds threshold_sweep.md.\n"
	"A loop is true when its frames' ground-truth positions are within\n"
	"[evaluation] true_distance_m (8 m); its transform is reported against 1 m / 5 deg.\n"
	"--threshold: the FAB-MAP probability the tables count at ([evaluation]\n"
	"loop_threshold, 0.5); a run made at a lower threshold can be judged at any\n"
	"threshold above it.\n";

double parseProbability(const std::string& s, const std::string& option)
{
	char* end = nullptr;
	const double v = std::strtod(s.c_str(), &end);
	if (s.empty() || *end || !(v >= 0 && v <= 1)) throw UsageError(option + ": '" + s + "' is not a probability in [0, 1]");
	return v;
}
}  // namespace

bool EvalApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	*this = EvalApp();
	const CommandLine cl(args, {"run", "ground-truth", "out", "config", "threshold", "thresholds"}, {"help"});
	if (cl.has("help"))
	{
		out << kUsage;
		return false;
	}
	if (!cl.positional().empty()) throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
	m_run_dir = cl.required("run");
	m_out_dir = cl.get("out", m_run_dir);
	m_ground_truth = cl.get("ground-truth");
	m_config = cl.get("config", defaultConfigPath());
	const auto cfg = openAppConfig(m_config);
	m_options.load(*cfg);
	LoopDetectionOptions loops;
	loops.load(*cfg);
	m_fusion = loops;
	if (cl.has("threshold")) m_options.loop_threshold = parseProbability(cl.get("threshold"), "--threshold");
	for (const auto& t : splitList(cl.get("thresholds"))) m_sweep.push_back(parseProbability(t, "--thresholds"));
	return true;
}

int EvalApp::run(std::ostream& out)
{
	const RunFolder run = readRunFolder(m_run_dir);
	std::string gt = m_ground_truth.empty() ? run.ground_truth : m_ground_truth;
	if (gt.empty())
		throw UsageError(m_run_dir + ": the run had no ground truth; give --ground-truth GT.txt");
	const Trajectory truth = readTumTrajectory(gt);
	fs::create_directories(m_out_dir);

	m_evaluation = evaluateRun(run, truth, m_options, m_fusion);
	const Evaluation& e = m_evaluation;
	const std::string name = fs::path(run.rawlog.empty() ? m_run_dir : run.rawlog).filename().string();
	const std::string table = evaluationTable(e) + "\nWhere recall is lost (revisit queries by the direction they were driven):\n\n" +
							  recallBreakdownTable(e);
	char head[256];
	std::snprintf(head, sizeof head,
				  "%s: %zu frames, %zu with a revisit available; at FAB-MAP threshold %.9g, true within %g m\n\n",
				  name.c_str(), e.truth.size(), e.revisit_queries.size(), m_options.loop_threshold,
				  m_options.true_distance_m);
	writeTextFileAtomically(m_out_dir + "/table.md", [&](std::ostream& o) { o << head << table; });
	writeEvaluationJson(m_out_dir + "/eval.json", e, fs::absolute(m_run_dir).string(), fs::absolute(gt).string());
	writePrCurvePlot(m_out_dir + "/pr_curve.png", e, name);
	const auto* orc = e.column("OR");
	writeEvaluationTrajectoryPlot(
		m_out_dir + "/trajectory_eval.png", e,
		name + ": OR " + std::to_string(orc->true_positives) + " true, " + std::to_string(orc->false_positives) +
			" false loops; " + std::to_string(e.missedRevisits().size()) + " of " +
			std::to_string(e.revisit_queries.size()) + " revisits missed");
	writeTransformErrorPlots(m_out_dir + "/transform_error_m.png", m_out_dir + "/transform_error_deg.png", e);

	out << head << table << "\n";
	for (const auto& c : e.curves)
	{
		char line[200];
		std::snprintf(line, sizeof line, "  %-22s recall at 100%% precision %5.1f%%, max F1 %.3f\n", c.name.c_str(),
					  100 * c.recallAtFullPrecision(), c.maxF1());
		out << line;
	}

	if (!m_sweep.empty())
	{
		std::vector<Evaluation> at;
		for (double t : m_sweep)
		{
			EvaluationOptions o = m_options;
			o.loop_threshold = t;
			at.push_back(evaluateRun(run, truth, o, m_fusion));
		}
		const std::string sweep = thresholdSweepTable(at);
		writeTextFileAtomically(m_out_dir + "/threshold_sweep.md", [&](std::ostream& o) { o << sweep; });
		out << "\n" << sweep;
	}
	out << "  wrote " << m_out_dir
		<< "/{eval.json,table.md,pr_curve.png,trajectory_eval.png,transform_error_m.png,transform_error_deg.png"
		<< (m_sweep.empty() ? "" : ",threshold_sweep.md") << "}\n";
	return 0;
}

}  // namespace placerec
