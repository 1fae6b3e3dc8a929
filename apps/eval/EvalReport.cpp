/* Multi-sensor place recognition (placerec). */
#include "EvalReport.h"

#include <placerec/app/ShareDirectory.h>
#include <placerec/io/AtomicFile.h>

#include "ChartPlot.h"
#include "TrajectoryPlot.h"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace placerec
{
namespace
{
/** The columns of the tables: the streams, OR and AND (not "run"). */
std::vector<const ColumnEvaluation*> tableColumns(const Evaluation& e)
{
	std::vector<const ColumnEvaluation*> out;
	for (const auto& c : e.columns)
		if (c.name != "run") out.push_back(&c);
	return out;
}

std::string title(const std::string& name)
{
	if (name == "video") return "Video";
	if (name == "lidar") return "Lidar";
	return name;
}

std::string percent(double v)
{
	char s[16];
	std::snprintf(s, sizeof s, "%.1f%%", 100 * v);
	return s;
}

unsigned curveColour(const std::string& name)
{
	if (name.rfind("video", 0) == 0) return plot_colour::kBlue;
	if (name.rfind("lidar", 0) == 0) return plot_colour::kGreen;
	if (name.rfind("OR", 0) == 0) return plot_colour::kRed;
	if (name.rfind("AND", 0) == 0) return plot_colour::kMagenta;
	return plot_colour::kGrey;
}
}  // namespace

std::string evaluationTable(const Evaluation& e)
{
	const auto cols = tableColumns(e);
	std::ostringstream o;
	o << "| |";
	for (const auto* c : cols) o << " " << title(c->name) << " |";
	o << "\n|---|";
	for (size_t i = 0; i < cols.size(); i++) o << "---|";
	o << "\n";
	auto row = [&](const char* label, auto value) {
		o << "| " << label << " |";
		for (const auto* c : cols) o << " " << value(*c) << " |";
		o << "\n";
	};
	row("True positives", [](const ColumnEvaluation& c) { return std::to_string(c.true_positives); });
	row("False positives", [](const ColumnEvaluation& c) { return std::to_string(c.false_positives); });
	row("Transform beyond the limits", [](const ColumnEvaluation& c) { return std::to_string(c.wrong_transforms); });
	row("True positives driven in reverse", [](const ColumnEvaluation& c) { return std::to_string(c.reverse_true_positives); });
	row("Recall (revisits found)", [](const ColumnEvaluation& c) {
		return percent(c.recall()) + " (" + std::to_string(c.recalled_queries) + " / " +
			   std::to_string(c.revisit_queries) + ")";
	});
	row("Precision", [](const ColumnEvaluation& c) { return percent(c.precision()); });
	return o.str();
}

std::string recallBreakdownTable(const Evaluation& e)
{
	std::ostringstream o;
	o << "| stream | revisits driven | revisit queries | best candidate true | true in top " << e.options.breakdown_top_k
	  << " | tentative loop true | accepted true |\n|---|---|---|---|---|---|---|\n";
	auto cell = [](size_t n, size_t of) { return std::to_string(n) + " (" + percent(of ? double(n) / double(of) : 0) + ")"; };
	for (const auto& b : e.breakdown)
		o << "| " << title(b.stream) << " | " << revisitDirectionName(b.direction) << " | " << b.revisit_queries << " | "
		  << cell(b.best_candidate_true, b.revisit_queries) << " | " << cell(b.top_k_true, b.revisit_queries) << " | "
		  << cell(b.tentative_true, b.revisit_queries) << " | " << cell(b.accepted_true, b.revisit_queries) << " |\n";
	return o.str();
}

std::string thresholdSweepTable(const std::vector<Evaluation>& evaluations)
{
	if (evaluations.empty()) return {};
	std::ostringstream o;
	o << "| FAB-MAP threshold |";
	for (const auto* c : tableColumns(evaluations.front())) o << " " << c->name << " true / false, recall |";
	o << "\n|---|";
	for (size_t i = 0; i < tableColumns(evaluations.front()).size(); i++) o << "---|";
	o << "\n";
	for (const auto& e : evaluations)
	{
		char cell[96];
		std::snprintf(cell, sizeof cell, "| %.9g |", e.options.loop_threshold);
		o << cell;
		for (const auto* c : tableColumns(e))
		{
			std::snprintf(cell, sizeof cell, " %zu / %zu, %.1f%% |", c->true_positives, c->false_positives,
						  100 * c->recall());
			o << cell;
		}
		o << "\n";
	}
	return o.str();
}

void writeEvaluationJson(const std::string& path, const Evaluation& e, const std::string& run_dir,
						 const std::string& ground_truth)
{
	writeTextFileAtomically(path, [&](std::ostream& o) {
		const auto& op = e.options;
		char buf[512];
		o << "{\n  \"tool\": \"placerec-eval\",\n  \"run\": \"" << jsonEscape(run_dir) << "\",\n  \"ground_truth\": \""
		  << jsonEscape(ground_truth) << "\",\n";
		std::snprintf(buf, sizeof buf,
					  "  \"options\": {\"true_distance_m\": %g, \"max_translation_error_m\": %g, "
					  "\"max_rotation_error_deg\": %g, \"exclusion_window_s\": %g, \"loop_threshold\": %.9g, "
					  "\"reverse_angle_deg\": %g},\n",
					  op.true_distance_m, op.max_translation_error_m, op.max_rotation_error_deg, op.exclusion_window_s,
					  op.loop_threshold, op.reverse_angle_deg);
		o << buf << "  \"frames\": " << e.truth.size() << ",\n  \"revisit_queries\": " << e.revisit_queries.size()
		  << ",\n  \"missed_revisits\": " << e.missedRevisits().size() << ",\n  \"columns\": [";
		for (size_t i = 0; i < e.columns.size(); i++)
		{
			const auto& c = e.columns[i];
			double max_t = 0, max_r = 0;
			for (const auto& l : c.loops)
				if (l.true_place) max_t = std::max(max_t, l.translation_error_m), max_r = std::max(max_r, l.rotation_error_deg);
			std::snprintf(buf, sizeof buf,
						  "%s\n    {\"name\": \"%s\", \"accepted\": %zu, \"true_positives\": %zu, \"false_positives\": %zu, "
						  "\"unknown\": %zu, \"correct_transforms\": %zu, \"wrong_transforms\": %zu, "
						  "\"reverse_true_positives\": %zu, \"revisit_queries\": %zu, \"recalled_queries\": %zu, "
						  "\"recall\": %.6f, \"precision\": %.6f, \"max_translation_error_m\": %.4f, "
						  "\"max_rotation_error_deg\": %.4f}",
						  i ? "," : "", jsonEscape(c.name).c_str(), c.loops.size(), c.true_positives, c.false_positives,
						  c.unknown, c.correct_transforms, c.wrong_transforms, c.reverse_true_positives, c.revisit_queries,
						  c.recalled_queries, c.recall(), c.precision(), max_t, max_r);
			o << buf;
		}
		o << "\n  ],\n  \"recall_breakdown\": [";
		for (size_t i = 0; i < e.breakdown.size(); i++)
		{
			const auto& b = e.breakdown[i];
			std::snprintf(buf, sizeof buf,
						  "%s\n    {\"stream\": \"%s\", \"direction\": \"%s\", \"revisit_queries\": %zu, "
						  "\"best_candidate_true\": %zu, \"top_k\": %d, \"top_k_true\": %zu, \"tentative_true\": %zu, "
						  "\"accepted_true\": %zu}",
						  i ? "," : "", jsonEscape(b.stream).c_str(), revisitDirectionName(b.direction), b.revisit_queries,
						  b.best_candidate_true, e.options.breakdown_top_k, b.top_k_true, b.tentative_true, b.accepted_true);
			o << buf;
		}
		o << "\n  ],\n  \"curves\": [";
		for (size_t i = 0; i < e.curves.size(); i++)
		{
			const auto& c = e.curves[i];
			std::snprintf(buf, sizeof buf, "%s\n    {\"name\": \"%s\", \"recall_at_full_precision\": %.6f, \"max_f1\": %.6f, \"points\": [",
						  i ? "," : "", jsonEscape(c.name).c_str(), c.recallAtFullPrecision(), c.maxF1());
			o << buf;
			for (size_t k = 0; k < c.points.size(); k++)
			{
				const auto& p = c.points[k];
				std::snprintf(buf, sizeof buf, "%s{\"threshold\": %.9g, \"positives\": %zu, \"true_positives\": %zu, "
							  "\"precision\": %.6f, \"recall\": %.6f}", k ? ", " : "", p.threshold, p.positives,
							  p.true_positives, p.precision, p.recall);
				o << buf;
			}
			o << "]}";
		}
		o << "\n  ]\n}\n";
	});
}

void writePrCurvePlot(const std::string& path, const Evaluation& e, const std::string& name)
{
	ChartData chart;
	chart.title = name + ": precision and recall as the FAB-MAP threshold falls";
	chart.x_label = "recall (revisits found)";
	chart.y_label = "precision";
	chart.x1 = 1;
	chart.y0 = 0;
	chart.y1 = 1.02;
	for (const auto& c : e.curves)
	{
		ChartSeries s;
		s.label = c.name;
		s.colour = curveColour(c.name);
		s.thickness = c.name.find("FAB-MAP only") != std::string::npos ? 1 : 2;
		s.markers = c.points.size() < 30;
		for (const auto& p : c.points) s.points.emplace_back(p.recall, p.precision);
		chart.series.push_back(std::move(s));
	}
	writeChart(path, chart);
}

void writeEvaluationTrajectoryPlot(const std::string& path, const Evaluation& e, const std::string& name)
{
	TrajectoryPlotData d;
	for (const auto& p : e.truth)
		d.positions.push_back(p ? std::optional<Eigen::Vector2d>(Eigen::Vector2d(p->x, p->y)) : std::nullopt);
	d.base_label = "frame";
	LoopLayer missed{"missed revisit", plot_colour::kOrange, {}};
	for (size_t q : e.missedRevisits()) missed.loops.emplace_back(q, q);
	LoopLayer good{"true loop (OR)", plot_colour::kRed, {}}, bad{"false loop (OR)", plot_colour::kMagenta, {}};
	if (const auto* c = e.column("OR"))
		for (const auto& l : c->loops) (l.true_place ? good : bad).loops.emplace_back(l.query_frame, l.match_frame);
	d.layers = {missed, good, bad};
	d.title = name;
	writeTrajectoryPlot(path, d);
}

void writeTransformErrorPlots(const std::string& path_translation, const std::string& path_rotation, const Evaluation& e)
{
	for (const bool rotation : {false, true})
	{
		ChartData chart;
		chart.title = rotation ? "rotation error of the true loops" : "translation error of the true loops";
		chart.x_label = rotation ? "degrees" : "metres";
		chart.y_label = "loops";
		const double max = rotation ? std::max(1.0, 2 * e.options.max_rotation_error_deg)
									: std::max(0.1, 2 * e.options.max_translation_error_m);
		chart.x1 = max;
		double top = 1;
		for (const auto& c : e.columns)
		{
			if (c.name == "AND" || c.name == "run") continue;
			std::vector<double> values;
			for (const auto& l : c.loops)
				if (l.true_place) values.push_back(rotation ? l.rotation_error_deg : l.translation_error_m);
			ChartSeries s;
			s.label = c.name + " (" + std::to_string(values.size()) + ")";
			s.colour = curveColour(c.name);
			s.points = histogramOutline(values, max, 40);
			for (const auto& p : s.points) top = std::max(top, p.y());
			chart.series.push_back(std::move(s));
		}
		chart.y1 = top * 1.1;
		writeChart(rotation ? path_rotation : path_translation, chart);
	}
}

}  // namespace placerec
