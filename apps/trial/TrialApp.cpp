/* Multi-sensor place recognition (placerec). */
#include "TrialApp.h"

#include <mrpt/config/CConfigFile.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/ModelFiles.h>

#include "ChartPlot.h"
#include "DetectApp.h"
#include "EvalApp.h"
#include "RawlogTool.h"
#include "TrajectoryPlot.h"

#include <placerec/sim/DriveSimulator.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

namespace placerec
{
namespace
{
namespace fs = std::filesystem;

const char* kUsage =
	"usage: placerec-trial urban|rural|lighting --out DIR [--seed N] [--length M] [--max-frames N]\n"
	"                      [--hours H1,H2,...] [--map-hour H (11.9833: 11:59)] [--sweep-from P] [--model MODEL.ini]\n"
	"                      [--config FILE.ini] [--quiet]\n"
	"The paper's trials on simulated drives (seeds 41 urban, 42 rural, 43 lighting by\n"
	"default; the default model is trained on seeds 2 and 3):\n"
	"  urban, rural  simulate the drive (DIR/drive), run placerec-detect at FAB-MAP\n"
	"                threshold --sweep-from (default: the configuration's [fabmap]\n"
	"                loop_probability_threshold, 0; DIR/run), evaluate at [evaluation]\n"
	"                loop_threshold (0; --sweep-from if higher) and at --sweep-from and\n"
	"                0.5, 0.9, ..., 0.999999 above it (DIR/eval/threshold_sweep.md)\n"
	"  lighting      simulate the loop once an hour (--hours, 9..21; DIR/drives), then\n"
	"                for each hour detect over the map run (its own drive at 11:59) followed by that\n"
	"                hour's run: DIR/lighting.md, lighting.json, lighting.png\n";

const std::vector<double> kSweep = {0.5, 0.9, 0.99, 0.999, 0.9999, 0.99999, 0.999999};

std::string number(double v)
{
	char s[32];
	std::snprintf(s, sizeof s, "%g", v);
	return s;
}

std::string percent(double fraction)
{
	char s[32];
	std::snprintf(s, sizeof s, "%.1f%%", 100 * fraction);
	return s;
}

std::string yesNo(bool ok) { return ok ? "yes" : "NO"; }

/** "11:59" for 11.9833. */
std::string clock(double hour)
{
	const int minutes = int(std::lround(hour * 60)) % (24 * 60);
	char s[32];
	std::snprintf(s, sizeof s, "%02d:%02d", minutes / 60, minutes % 60);
	return s;
}

/** The drives' common settings: those of the acceptance drives. */
const std::vector<std::string> kDriveArgs = {"--rate", "0.9", "--speed", "10", "--azimuth-resolution", "0.5",
											 "--image-format", "jpg"};
}  // namespace

const LightingHour::Column* LightingHour::column(const std::string& name) const
{
	for (const auto& c : columns)
		if (c.name == name) return &c;
	return nullptr;
}

bool TrialApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	*this = TrialApp();
	const CommandLine cl(
		args, {"out", "seed", "length", "max-frames", "hours", "map-hour", "sweep-from", "model", "config"},
		{"help", "quiet"});
	if (cl.has("help"))
	{
		out << kUsage;
		return false;
	}
	if (cl.positional().size() != 1) throw UsageError("name one trial: urban, rural or lighting");
	m_trial = cl.positional()[0];
	if (m_trial != "urban" && m_trial != "rural" && m_trial != "lighting")
		throw UsageError("unknown trial '" + m_trial + "' (valid: urban, rural, lighting)");
	m_out_dir = cl.required("out");
	const double seed = cl.getDouble("seed", m_trial == "urban" ? 41 : m_trial == "rural" ? 42 : 43);
	if (seed < 0 || seed != std::floor(seed)) throw UsageError("--seed must be a non-negative integer");
	m_seed = (unsigned long)seed;
	m_length_m = cl.getDouble("length", m_trial == "urban" ? 1360 : m_trial == "rural" ? 2400 : 1000);
	m_max_frames = cl.get("max-frames");
	m_hours = cl.get("hours");
	if (!m_hours.empty() && m_trial != "lighting") throw UsageError("--hours is for the lighting trial");
	m_map_hour = cl.getDouble("map-hour", 11 + 59.0 / 60);
	for (const auto& h : splitList(m_hours))
	{
		char* end = nullptr;
		const double v = std::strtod(h.c_str(), &end);
		if (*end || !(v >= 0 && v < 24)) throw UsageError("--hours: '" + h + "' is not an hour of the day");
	}
	for (double h : lightingHours())
		if (std::lround(h * 60) == std::lround(m_map_hour * 60))
			throw UsageError("--hours: " + clock(h) + " is the map's time; the map must be a drive of its own");
	m_config = cl.get("config", defaultConfigPath());
	m_model = cl.get("model", defaultModelPath());
	m_quiet = cl.has("quiet");
	const auto cfg = openAppConfig(m_config);  // a bad configuration fails before any work
	// By default the trial runs the detector as a user would, at the
	// configuration's own threshold.
	FabMapOptions fabmap;
	fabmap.load(*cfg);
	m_sweep_from = cl.getDouble("sweep-from", fabmap.loop_probability_threshold);
	if (!(m_sweep_from >= 0 && m_sweep_from < 1)) throw UsageError("--sweep-from must be a probability in [0, 1)");
	return true;
}

std::vector<std::string> TrialApp::simulationArgs(const std::string& out_dir) const
{
	std::vector<std::string> a = {"--profile", m_trial, "--seed", std::to_string(m_seed), "--length", number(m_length_m),
								  "--out", out_dir};
	a.insert(a.end(), kDriveArgs.begin(), kDriveArgs.end());
	if (!m_max_frames.empty()) a.insert(a.end(), {"--max-frames", m_max_frames});
	if (m_trial == "lighting")
	{
		// The map is its own drive: a run at the map hour would share the
		// query run's sensor noise (the simulator seeds a run by its time).
		std::string hours = number(m_map_hour);
		for (double h : lightingHours())
			if (h != m_map_hour) hours += "," + number(h);
		a.insert(a.end(), {"--hours", hours});
	}
	return a;
}

std::vector<double> TrialApp::lightingHours() const
{
	std::vector<double> hours;
	for (const auto& h : splitList(m_hours.empty() ? "9,10,11,12,13,14,15,16,17,18,19,20,21" : m_hours))
		hours.push_back(std::stod(h));
	return hours;
}

int TrialApp::run(std::ostream& out)
{
	fs::create_directories(m_out_dir);
	return m_trial == "lighting" ? runLightingTrial(out) : runDriveTrial(out);
}

int TrialApp::runDriveTrial(std::ostream& out)
{
	const std::string drive = m_out_dir + "/drive";
	std::ostringstream quiet;
	std::ostream& log = m_quiet ? quiet : out;
	if (rawlog_tool::simulate(simulationArgs(drive), log) != 0) throw std::runtime_error("simulation failed");

	// The run is made at the sweep's lowest threshold so that every point of
	// the sweep has its verification; FAB-MAP's posterior does not depend
	// on the threshold (merging of revisits has its own). A run cannot be
	// judged below the threshold it was made at.
	const std::string ini = m_out_dir + "/trial.ini";
	fs::copy_file(m_config, ini, fs::copy_options::overwrite_existing);
	{
		mrpt::config::CConfigFile c(ini);
		c.write("fabmap", "loop_probability_threshold", number(m_sweep_from));
		EvaluationOptions judged;
		judged.load(c);
		c.write("evaluation", "loop_threshold", number(std::max(judged.loop_threshold, m_sweep_from)));
	}
	DetectApp detect;
	std::vector<std::string> detect_args = {"--config",		  ini, "--rawlog", drive + "/drive.rawlog", "--out",
											m_out_dir + "/run", "--ground-truth", drive + "/ground_truth.txt",
											"--model",		  m_model};
	if (m_quiet) detect_args.push_back("--quiet");
	detect.initialize(detect_args, log);
	std::ostringstream warnings;
	if (detect.run(log, warnings) != 0) throw std::runtime_error("placerec-detect failed: " + warnings.str());

	std::string sweep = number(m_sweep_from);
	for (double t : kSweep)
		if (t > m_sweep_from) sweep += "," + number(t);
	EvalApp eval;
	eval.initialize({"--run", m_out_dir + "/run", "--out", m_out_dir + "/eval", "--config", ini, "--thresholds", sweep},
					out);
	eval.run(out);
	m_evaluation = eval.evaluation();

	const Evaluation& e = m_evaluation;
	double best_stream = 0;
	bool no_false = true;
	for (const auto& c : e.columns)
	{
		if (c.name == "AND" || c.name == "run") continue;
		// A loop at the right place with a wrong transform is as harmful to
		// a back end as one at the wrong place.
		no_false = no_false && c.false_positives == 0 && c.wrong_transforms == 0;
		if (c.name != "OR") best_stream = std::max(best_stream, c.recall());
	}
	const auto* orc = e.column("OR");
	const auto* lidar = e.column("lidar");
	out << "\ntrial " << m_trial << " (seed " << m_seed << "), at FAB-MAP threshold " << number(e.options.loop_threshold)
		<< ":\n  zero false loops and wrong transforms in every stream and OR: " << yesNo(no_false)
		<< "\n  OR recall " << percent(orc->recall()) << " >= the better stream's " << percent(best_stream) << ": " << yesNo(orc->recall() >= best_stream - 1e-12) << "\n  lidar true loops driven in reverse: "
		<< (lidar ? lidar->reverse_true_positives : 0) << "\n";
	return 0;
}

int TrialApp::runLightingTrial(std::ostream& out)
{
	const std::string drives = m_out_dir + "/drives";
	std::ostringstream quiet;
	std::ostream& log = m_quiet ? quiet : out;
	if (rawlog_tool::simulate(simulationArgs(drives), log) != 0) throw std::runtime_error("simulation failed");

	const auto cfg = openAppConfig(m_config);
	LoopDetectorSettings settings;
	settings.load(*cfg);
	EvaluationOptions eval;
	eval.load(*cfg);
	const double threshold = eval.loop_threshold;
	settings.fabmap.loop_probability_threshold = std::min(settings.fabmap.loop_probability_threshold, threshold);

	// Each hour's run, in memory (a loop of a hundred frames or so), with
	// each frame's ground-truth pose.
	struct Run
	{
		double hour;
		std::vector<SensorFrame> frames;
		std::vector<std::optional<mrpt::math::TPose3D>> truth;
	};
	sim::DriveOptions layout;
	layout.profile = sim::Profile::Lighting;
	layout.out_dir = drives;
	auto load = [&](double hour) {
		Run r;
		r.hour = hour;
		const std::string dir = sim::runFolder(layout, hour);
		DriveReader(dir + "/drive.rawlog", settings.reading).read([&](SensorFrame& f) { r.frames.push_back(f); });
		const Trajectory truth = readTumTrajectory(dir + "/ground_truth.txt");
		for (const auto& f : r.frames) r.truth.push_back(truth.interpolate(f.timestamp_s, 1.0));
		return r;
	};
	const std::vector<double> hours = lightingHours();
	const Run map = load(m_map_hour);

	std::optional<ProgressBar> progress;
	if (!m_quiet) progress.emplace("lighting trial");
	for (size_t k = 0; k < hours.size(); k++)
	{
		const Run query = load(hours[k]);
		if (progress) progress->update(double(k) / double(hours.size()), "hour " + number(hours[k]));
		const auto detector = settings.makeDetector(m_model);
		for (const auto& f : map.frames) detector->process(f);
		LightingHour h;
		h.hour = hours[k];
		for (const char* c : {"video", "lidar", "OR"}) h.columns.push_back({c});
		const size_t offset = map.frames.size();
		for (size_t i = 0; i < query.frames.size(); i++)
		{
			SensorFrame f = query.frames[i];
			f.index = offset + f.index;
			const FrameResult r = detector->process(f);
			const auto& here = query.truth[i];
			if (!here) continue;
			// A revisit is available where a map frame is within reach.
			bool reachable = false;
			for (const auto& p : map.truth)
				reachable = reachable || (p && std::hypot(p->x - here->x, p->y - here->y) <= eval.true_distance_m);
			if (reachable) h.queries++;
			auto judge = [&](LightingHour::Column& c, size_t match, double probability) {
				if (match >= offset || probability < threshold) return;  // a loop within the hour's run
				const auto& there = map.truth[match];
				if (!there) return;
				const bool is_true = std::hypot(there->x - here->x, there->y - here->y) <= eval.true_distance_m;
				(is_true ? c.true_positives : c.false_positives)++;
				if (is_true && reachable) c.recalled++;
			};
			for (const auto& s : r.streams)
				if (s.loop && s.loop->verification.accepted)
					for (auto& c : h.columns)
						if (c.name == s.stream) judge(c, s.loop->match_frame, s.loop->probability);
			LoopDetectionOptions o = settings.loops;
			o.fusion = "or";
			if (const auto fused = fuseStreamLoops(r.streams, o)) judge(h.columns[2], fused->match_frame, fused->probability);
		}
		m_lighting.push_back(h);
	}
	if (progress) progress->finish();

	// Table, JSON and the recall-per-hour chart.
	std::ostringstream table;
	table << "| hour | queries | video true / false, recall | lidar true / false, recall | OR true / false, recall |\n"
		  << "|---|---|---|---|---|\n";
	for (const auto& h : m_lighting)
	{
		char row[256];
		std::snprintf(row, sizeof row, "| %s | %zu |", clock(h.hour).c_str(), h.queries);
		table << row;
		for (const auto& c : h.columns)
		{
			std::snprintf(row, sizeof row, " %zu / %zu, %.1f%% |", c.true_positives, c.false_positives,
						  100 * c.recall(h.queries));
			table << row;
		}
		table << "\n";
	}
	writeTextFileAtomically(m_out_dir + "/lighting.md", [&](std::ostream& o) {
		o << "Lighting trial (seed " << m_seed << "): the " << clock(m_map_hour)
		  << " run as the map, each hour's run as the second loop; FAB-MAP threshold " << number(threshold)
		  << ", true within " << number(eval.true_distance_m) << " m\n\n"
		  << table.str();
	});
	writeTextFileAtomically(m_out_dir + "/lighting.json", [&](std::ostream& o) {
		o << "{\n  \"tool\": \"placerec-trial\",\n  \"trial\": \"lighting\",\n  \"seed\": " << m_seed
		  << ",\n  \"map_hour\": " << number(m_map_hour) << ",\n  \"loop_threshold\": " << number(threshold)
		  << ",\n  \"hours\": [";
		for (size_t i = 0; i < m_lighting.size(); i++)
		{
			const auto& h = m_lighting[i];
			o << (i ? "," : "") << "\n    {\"hour\": " << number(h.hour) << ", \"queries\": " << h.queries;
			for (const auto& c : h.columns)
				o << ", \"" << c.name << "\": {\"true_positives\": " << c.true_positives
				  << ", \"false_positives\": " << c.false_positives << ", \"recall\": " << number(c.recall(h.queries))
				  << "}";
			o << "}";
		}
		o << "\n  ]\n}\n";
	});
	ChartData chart;
	chart.title = "Lighting trial: recall of each hour's loop against the " + clock(m_map_hour) + " map";
	chart.x_label = "hour of day";
	chart.y_label = "recall";
	chart.x0 = hours.front() - 0.5;
	chart.x1 = hours.back() + 0.5;
	chart.y1 = 1.0;
	for (const auto& [name, colour] : {std::pair{"video", plot_colour::kBlue}, std::pair{"lidar", plot_colour::kGreen},
									   std::pair{"OR", plot_colour::kRed}})
	{
		ChartSeries s;
		s.label = name;
		s.colour = colour;
		s.markers = true;
		for (const auto& h : m_lighting) s.points.emplace_back(h.hour, h.column(name)->recall(h.queries));
		chart.series.push_back(std::move(s));
	}
	writeChart(m_out_dir + "/lighting.png", chart);

	out << table.str();
	const LightingHour *noon = nullptr, *night = nullptr;
	for (const auto& h : m_lighting)
	{
		if (!noon || std::abs(h.hour - m_map_hour) < std::abs(noon->hour - m_map_hour)) noon = &h;
		if (!night || h.hour > night->hour) night = &h;
	}
	size_t false_loops = 0;
	for (const auto& h : m_lighting)
		for (const auto& c : h.columns) false_loops += c.false_positives;
	auto recall = [](const LightingHour* h, const char* c) { return h->column(c)->recall(h->queries); };
	out << "\ntrial lighting (seed " << m_seed << "), at FAB-MAP threshold " << number(threshold)
		<< ":\n  zero false loops at every hour: " << yesNo(false_loops == 0) << " (" << false_loops << ")"
		<< "\n  lidar recall " << percent(recall(night, "lidar")) << " at " << clock(night->hour) << " vs "
		<< percent(recall(noon, "lidar")) << " at " << clock(noon->hour) << ", within 10 points: " << yesNo(std::abs(recall(night, "lidar") - recall(noon, "lidar")) <= 0.1)
		<< "\n  video recall " << percent(recall(night, "video")) << " at " << clock(night->hour) << " vs "
		<< percent(recall(noon, "video")) << " at " << clock(noon->hour) << "\n"
		<< "  wrote " << m_out_dir << "/{lighting.md,lighting.json,lighting.png}\n";
	return 0;
}

}  // namespace placerec
