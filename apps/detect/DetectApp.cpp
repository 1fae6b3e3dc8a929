/* Multi-sensor place recognition (placerec). */
#include "DetectApp.h"

#include "FabMapStage.h"
#include "LoopTables.h"
#include "TrajectoryPlot.h"

#include <mrpt/core/format.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/app/StopSignals.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/StagedFolder.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/ModelFiles.h>
#include <placerec/slam/DriveLoopCloser.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <ostream>

namespace placerec
{
namespace fs = std::filesystem;

std::string defaultSampleRawlog() { return shareDirectory() + "/sample/urban/drive.rawlog"; }

namespace
{
const char* kUsage =
	"usage: placerec-detect [--rawlog FILE] [--config FILE.ini] [--model MODEL.ini] [--out DIR]\n"
	"                       [--ground-truth GT.txt] [--quiet]\n"
	"       placerec-detect ... [--fabmap-video M.fabmap [--vocabulary-video video.voc]]\n"
	"                           [--fabmap-lidar M.fabmap [--vocabulary-lidar lidar.voc]]\n"
	"  --rawlog        drive to process (default: the bundled sample drive)\n"
	"  --config        INI configuration (default: share/placerec/config-ini/placerec.ini)\n"
	"  --model         trained model manifest (placerec-train model; default: the bundled\n"
	"                  model when no --fabmap-* is given)\n"
	"  --out           run folder to write (default: placerec-run)\n"
	"  --ground-truth  TUM trajectory of the vehicle (default: RAWLOG_ground_truth.txt, else\n"
	"                  ground_truth.txt beside the rawlog, if present)\n"
	"  --fabmap-X, --vocabulary-X  one stream's parts instead of a model; --fabmap-X alone runs\n"
	"                  FAB-MAP over the rawlog's appearance records (candidates only)\n";

constexpr size_t kWarningsShown = 10;

std::string optionalNumber(const std::optional<double>& v, const char* fmt = "%.3f")
{
	return v ? mrpt::format(fmt, *v) : std::string();
}

/** The gate a rejection names, without its numbers ("too few inliers"). */
std::string gateOf(const std::string& reason)
{
	const auto cut = reason.find(" (");
	return cut == std::string::npos ? reason : reason.substr(0, cut);
}

void countLoopTruth(
	StreamCounts& c, const Trajectory& gt, const std::vector<double>& times, size_t query, size_t match,
	const mrpt::math::TPose3D& T)
{
	if (gt.empty()) return;
	const LoopTruth truth = loopAgainstGroundTruth(gt, times.at(query), times.at(match), T);
	if (!truth.known) return;
	if (!truth.isTrue())
	{
		c.accepted_false++;
		return;
	}
	c.accepted_true++;
	c.max_translation_error_m = std::max(c.max_translation_error_m, truth.translation_error_m);
	c.max_rotation_error_deg = std::max(c.max_rotation_error_deg, truth.rotation_error_deg);
	const auto q = gt.interpolate(times.at(query), 1.0), m = gt.interpolate(times.at(match), 1.0);
	if (std::abs(mrpt::math::wrapToPi(q->yaw - m->yaw)) > M_PI / 2) c.accepted_reverse++;
}

void writeCounts(std::ostream& o, const StreamCounts& c, bool with_truth)
{
	o << "{\"stream\": \"" << c.stream << "\", \"frames\": " << c.frames
	  << ", \"frames_without_features\": " << c.frames_without_features << ", \"places\": " << c.places
	  << ", \"tentative_loops\": " << c.tentative_loops << ", \"accepted\": " << c.accepted
	  << ", \"rejected\": " << c.rejected << ", \"rejected_by\": {";
	std::string sep;
	for (const auto& [gate, n] : c.rejected_by) o << std::exchange(sep, ", ") << "\"" << jsonEscape(gate) << "\": " << n;
	o << "}";
	if (with_truth)
		o << ", \"accepted_true\": " << c.accepted_true << ", \"accepted_false\": " << c.accepted_false
		  << ", \"accepted_reverse\": " << c.accepted_reverse
		  << mrpt::format(
				 ", \"max_translation_error_m\": %.4f, \"max_rotation_error_deg\": %.4f", c.max_translation_error_m,
				 c.max_rotation_error_deg);
	o << mrpt::format(
		", \"milliseconds\": {\"features\": %.1f, \"fabmap\": %.1f, \"verification\": %.1f}}", c.features_ms,
		c.fabmap_ms, c.verification_ms);
}
}  // namespace

bool DetectApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(
		args,
		{"rawlog", "config", "out", "ground-truth", "model", "fabmap-video", "fabmap-lidar", "vocabulary-video",
		 "vocabulary-lidar"},
		{"help", "quiet"});
	if (cl.has("help"))
	{
		out << kUsage;
		return false;
	}
	if (!cl.positional().empty())
		throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
	m_rawlog = cl.get("rawlog", defaultSampleRawlog());
	m_config = cl.get("config", defaultConfigPath());
	m_out_dir = cl.get("out", "placerec-run");
	m_quiet = cl.has("quiet");
	m_ground_truth = cl.get("ground-truth");
	m_ground_truth_found = false;
	m_model = cl.get("model");
	m_fabmap_video = cl.get("fabmap-video");
	m_fabmap_lidar = cl.get("fabmap-lidar");
	m_vocabulary_video = cl.get("vocabulary-video");
	m_vocabulary_lidar = cl.get("vocabulary-lidar");
	if (!m_vocabulary_video.empty() && m_fabmap_video.empty())
		throw UsageError("--vocabulary-video needs --fabmap-video (the video FAB-MAP model)");
	if (!m_vocabulary_lidar.empty() && m_fabmap_lidar.empty())
		throw UsageError("--vocabulary-lidar needs --fabmap-lidar (the lidar FAB-MAP model)");
	const bool parts = !m_fabmap_video.empty() || !m_fabmap_lidar.empty();
	if (parts && !m_model.empty()) throw UsageError("give --model or --fabmap-* (a stream's parts), not both");
	if (!parts && m_model.empty() && mrpt::system::fileExists(defaultModelPath())) m_model = defaultModelPath();
	if (m_ground_truth.empty())
	{
		// import-* name it after the rawlog; simulate writes one drive per
		// folder, its truth beside it.
		const std::string named = rawlogStem(m_rawlog) + "_ground_truth.txt";
		const std::string in_folder = (fs::path(m_rawlog).parent_path() / "ground_truth.txt").string();
		if (mrpt::system::fileExists(named))
			m_ground_truth = named;
		else if (mrpt::system::fileExists(in_folder))
			m_ground_truth = in_folder;
		m_ground_truth_found = !m_ground_truth.empty();
	}

	const auto cfg = openAppConfig(m_config);
	m_options.load(*cfg);
	m_fabmap_options.load(*cfg);
	m_vdlsd.load(*cfg);
	m_sift.load(*cfg);
	m_quantisation.load(*cfg);
	m_verification.load(*cfg);
	m_loop_options.load(*cfg);
	m_graph_options.load(*cfg);
	return true;
}

int DetectApp::run(std::ostream& out) { return run(out, std::cerr); }

int DetectApp::run(std::ostream& out, std::ostream& warnings)
{
	try
	{
		return runDrive(out, warnings);
	}
	catch (const std::runtime_error& e)
	{
		// A write that failed names the output, not its staging copy.
		const std::string message = e.what(), named = withoutStagingFolder(message);
		if (named == message) throw;
		throw std::runtime_error(named);
	}
}

int DetectApp::runDrive(std::ostream& out, std::ostream& warnings)
{
	const auto t_start = std::chrono::steady_clock::now();
	m_summary = DetectSummary();
	m_summary.fusion = m_loop_options.fusion;

	// Input is checked before anything is written.
	if (!mrpt::system::fileExists(m_rawlog)) throw InputError(m_rawlog, "rawlog file does not exist");
	Trajectory ground_truth;
	if (!m_ground_truth.empty())
	{
		try
		{
			ground_truth = readTumTrajectory(m_ground_truth);
		}
		catch (const InputError& e)
		{
			// A file found by its name alone (MRPT's own datasets name
			// other formats *_ground_truth.txt) is no reason to refuse the
			// drive; one the user named is.
			if (!m_ground_truth_found) throw;
			warnings << "placerec-detect: warning: " << e.what()
					 << " (found beside the rawlog, not a TUM trajectory: the run goes on without ground truth)\n";
			m_ground_truth.clear();
		}
	}
	std::vector<StreamModel> models;
	if (!m_model.empty()) models = loadModel(m_model, m_vdlsd, m_sift, m_quantisation);
	// A stream's parts: with its vocabulary it joins the loop detector,
	// without it FAB-MAP reads the rawlog's appearance records.
	std::vector<FabMapStage::Stream> record_streams;
	for (const auto& [name, fabmap, vocabulary] :
		 {std::tuple{"video", m_fabmap_video, m_vocabulary_video}, std::tuple{"lidar", m_fabmap_lidar, m_vocabulary_lidar}})
	{
		if (fabmap.empty()) continue;
		if (vocabulary.empty())
		{
			record_streams.push_back(
				{name, std::make_shared<FabMapModel>(loadFabMapModel(fabmap)), {}, {},
				 m_loop_options.hypothesisRule(m_fabmap_options.loop_probability_threshold, name),
				 m_loop_options.reportingHypotheses(m_fabmap_options, name)});
			continue;
		}
		models.push_back(loadStreamModel(name, vocabulary, fabmap, m_vdlsd, m_sift, m_quantisation));
	}
	std::unique_ptr<LoopDetector> made;
	if (!models.empty()) made = std::make_unique<LoopDetector>(models, m_fabmap_options, m_verification, m_loop_options);
	// Loops are closed as the frames come: each frame's loop rows are
	// flushed to loops.csv.partial, the online graph optimised every
	// optimise_every_loops loops; the graph written at the end is the
	// whole drive's.
	DriveLoopCloser closer(std::move(made), m_verification, m_graph_options);
	const LoopDetector* detector = closer.detector();

	// The run folder must be writable before hours of processing start.
	// Every output but the live loops.csv.partial is staged: a run that
	// fails leaves the earlier run's folder as it was, all of it.
	StagedFolder run_folder(m_out_dir);
	const std::string frames_path = run_folder.file("frames.csv");
	std::ofstream csv(frames_path);
	if (!csv) throw std::runtime_error(frames_path + ": cannot open for writing");
	std::optional<LoopsCsv> loops_csv;
	std::optional<CandidatesCsv> candidates_csv;
	if (detector)
	{
		loops_csv.emplace(m_out_dir + "/loops.csv");
		candidates_csv.emplace(run_folder.file("candidates.csv"));
		for (const auto& s : detector->streams()) m_summary.streams.emplace_back().stream = s;
	}
	m_summary.fused.stream = "fused";

	// Rows wait for the end of the drive: the odometry and ground-truth
	// columns interpolate trajectories that are only complete then.
	struct Row
	{
		size_t index;
		double t;
		size_t points;
		std::string model, image;
	};
	std::vector<Row> rows;
	const std::vector<double>& frame_times = closer.frameTimes();
	std::vector<std::pair<size_t, size_t>> rejected_loops;
	size_t warned = 0;
	auto warn = [&](const std::string& text) {
		if (warned++ < kWarningsShown) warnings << "placerec-detect: warning: " << text << "\n";
	};

	DriveReader reader(m_rawlog, m_options);
	reader.onBadObservation([&](const InputError& e) { warn(std::string(e.what()) + " (observation skipped)"); });
	// A recording cut by a power loss or a full disk is still a drive: its
	// results are those of the frames before the break.
	reader.onBrokenRawlog([&](const RawlogBreak& b) {
		warnings << "placerec-detect: warning: " << m_rawlog << ": " << b.describe()
				 << "; the results are for the drive up to there (report.json: input_complete false)\n";
	});
	// Ctrl-C or SIGTERM ends the drive at the next record: the results are
	// written for the frames read, marked as stopped (a second signal kills).
	// Installed until the run returns, so outputs being written complete.
	const StopSignals stop_signals;
	reader.stopWhen(&StopSignals::requested);
	ProgressBar progress("placerec-detect: " + fs::path(m_rawlog).filename().string());
	const DriveSummary drive = reader.read(
		[&](SensorFrame& f) {
			Row r{f.index, f.timestamp_s, 0, "", ""};
			if (f.lidar)
			{
				r.points = f.lidar->size();
				r.model = f.lidar->lidar_model;
			}
			if (f.stereo) r.image = mrpt::format("%dx%d", f.stereo->left.cols, f.stereo->left.rows);
			rows.push_back(r);
			const ClosedFrame closed = closer.process(f, reader.odometrySoFar());
			if (!closed.detection) return;
			const FrameResult& result = *closed.detection;
			loops_csv->add(result, frame_times);
			candidates_csv->add(result);
			for (size_t k = 0; k < result.streams.size(); k++)
			{
				const auto& s = result.streams[k];
				auto& c = m_summary.streams[k];
				if (!s.has_sensor) continue;
				c.frames++;
				if (s.features == 0)
				{
					c.frames_without_features++;
					warn(mrpt::format("frame %zu: the %s stream found no features (empty scan or blank image)",
									  f.index, s.stream.c_str()));
				}
				c.features_ms += s.features_ms;
				c.fabmap_ms += s.fabmap_ms;
				c.verification_ms += s.verification_ms;
				if (!s.loop) continue;
				c.tentative_loops++;
				const auto& v = s.loop->verification;
				if (v.accepted)
				{
					c.accepted++;
					countLoopTruth(c, ground_truth, frame_times, s.loop->query_frame, s.loop->match_frame, v.T_match_query);
				}
				else
				{
					c.rejected++;
					c.rejected_by[gateOf(v.reason)]++;
				}
			}
			if (result.fused)
			{
				m_summary.fused.accepted++;
				countLoopTruth(m_summary.fused, ground_truth, frame_times, result.fused->query_frame,
							   result.fused->match_frame, result.fused->T_match_query);
			}
			else
				for (const auto& s : result.streams)
					if (s.loop && !s.loop->verification.accepted)
					{
						rejected_loops.emplace_back(s.loop->query_frame, s.loop->match_frame);
						break;
					}
		},
		[&](double fraction) {
			if (!m_quiet)
				progress.update(
					fraction, mrpt::format("%zu frames, %zu loops", rows.size(), m_summary.fused.accepted));
		});
	if (!m_quiet) progress.finish(mrpt::format("%zu frames, %zu loops", rows.size(), m_summary.fused.accepted));
	m_summary.drive = drive;
	// Nothing to write about: the rawlog holds no sensor the pipeline reads
	// (a 2-D laser log, an odometry log), so an empty run folder would only
	// hide the mistake.
	if (drive.frames == 0 && !drive.stopped)
		throw InputError(m_rawlog, mrpt::format(
									   "no frame the pipeline can use: no Velodyne scan, point cloud or stereo pair was "
									   "read (%zu records of other kinds, %zu bad observations; 'placerec-rawlog info "
									   "%s' lists what it holds)",
									   drive.ignored_records + drive.odometry_records + drive.gps_fixes,
									   drive.bad_observations, m_rawlog.c_str()));
	if (drive.stopped)
		warnings << "placerec-detect: warning: stopped by signal " << StopSignals::signal()
				 << ": the results are for the " << drive.frames
				 << " frames read (report.json: input_complete false, stopped true)\n";
	if (warned > kWarningsShown)
		warnings << "placerec-detect: " << warned - kWarningsShown << " more warnings (counted in report.json)\n";
	if (detector)
		for (size_t k = 0; k < m_summary.streams.size(); k++)
		{
			m_summary.streams[k].places = detector->places(k);
			if (m_summary.streams[k].frames == 0)
				warnings << "placerec-detect: the rawlog has no " << (m_summary.streams[k].stream == "video" ? "stereo images" : "lidar scans")
						 << ": the " << m_summary.streams[k].stream << " stream did not run\n";
		}

	csv << "frame,timestamp_s,lidar_points,lidar_model,stereo_image,odom_x,odom_y,odom_z,gt_x,gt_y,gt_z\n";
	size_t with_gt = 0;
	for (const auto& r : rows)
	{
		const auto odo = reader.odometry().interpolate(r.t, 1.0);
		const auto gt = ground_truth.interpolate(r.t, 1.0);
		if (gt) with_gt++;
		auto coord = [](const std::optional<mrpt::math::TPose3D>& p, int i) {
			return p ? std::optional<double>((*p)[i]) : std::nullopt;
		};
		csv << r.index << mrpt::format(",%.6f,", r.t) << r.points << "," << r.model << "," << r.image << ","
			<< optionalNumber(coord(odo, 0)) << "," << optionalNumber(coord(odo, 1)) << ","
			<< optionalNumber(coord(odo, 2)) << "," << optionalNumber(coord(gt, 0)) << ","
			<< optionalNumber(coord(gt, 1)) << "," << optionalNumber(coord(gt, 2)) << "\n";
	}
	csv.close();
	if (!csv) throwWriteFailed(frames_path);

	// FAB-MAP over appearance records runs before frames.csv is committed:
	// if it fails, the run folder keeps the previous run's files untouched.
	std::vector<FabMapStreamSummary> record_fabmap;
	if (!record_streams.empty())
	{
		const FabMapStage stage(record_streams, m_options.grouping.max_time_difference_s);
		record_fabmap = stage.run(m_rawlog, frame_times, run_folder.file("candidates.csv"), m_quiet);
	}

	// The pose graph: odometry (or registration) chain plus accepted loops.
	DrivePoseGraph graph = closer.finish(reader.odometry());
	m_summary.chain_source = graph.chain_source;
	m_summary.online_optimisations = closer.onlineOptimisations();
	m_summary.graph_nodes = graph.graph.nodes();
	m_summary.graph_edges = graph.graph.edges();
	m_summary.loop_edges = graph.loop_edges;
	PoseGraphOptimisation optimisation;
	Trajectory optimised;
	const bool has_graph = graph.graph.nodes() >= 2;
	if (has_graph)
	{
		graph.graph.save(run_folder.file("graph_odometry.graph"));
		const Trajectory before = graph.graph.trajectory();
		writeTumTrajectory(run_folder.file("trajectory_odometry.txt"), before);
		optimisation = graph.graph.optimise();
		graph.graph.save(run_folder.file("graph_optimized.graph"));
		optimised = graph.graph.trajectory();
		writeTumTrajectory(run_folder.file("trajectory_optimized.txt"), optimised);
		if (!ground_truth.empty())
		{
			m_summary.error_odometry = absoluteTrajectoryError(before, ground_truth);
			m_summary.error_optimised = absoluteTrajectoryError(optimised, ground_truth);
			m_summary.relative_odometry = relativePoseError(before, ground_truth);
			m_summary.relative_optimised = relativePoseError(optimised, ground_truth);
		}
	}
	else
		for (const char* name : {"graph_odometry.graph", "graph_optimized.graph", "trajectory_odometry.txt",
								 "trajectory_optimized.txt"})
			run_folder.removeOnCommit(name);

	if (detector)
	{
		const std::string title = fs::path(m_rawlog).filename().string() + ": " + std::to_string(closer.loops().size()) +
								  " loops accepted (" + m_loop_options.fusion + "), " +
								  std::to_string(rejected_loops.size()) + " rejected by verification" +
								  (ground_truth.empty() ? "" : "; ground truth");
		const Trajectory& where = !ground_truth.empty() ? ground_truth : optimised;
		std::vector<std::optional<Eigen::Vector2d>> positions;
		for (double t : frame_times)
		{
			const auto p = where.interpolate(t, 1.0);
			positions.push_back(p ? std::optional<Eigen::Vector2d>(Eigen::Vector2d(p->x, p->y)) : std::nullopt);
		}
		std::vector<std::pair<size_t, size_t>> accepted;
		for (const auto& l : closer.loops()) accepted.emplace_back(l.query_frame, l.match_frame);
		const TrajectoryPlotData plot = detectionPlot(std::move(positions), std::move(accepted), rejected_loops, title);
		writeTrajectoryPlot(run_folder.file("trajectory.png"), plot);
		loops_csv->commit(run_folder.file("loops.csv"));
		candidates_csv->commit();
	}
	else
	{
		run_folder.removeOnCommit("loops.csv");
		run_folder.removeOnCommit("trajectory.png");
		if (record_fabmap.empty()) run_folder.removeOnCommit("candidates.csv");
	}

	// Each optional output is written, or an earlier run's copy removed, so
	// the folder describes this run only.
	auto writeOrRemove = [&](const std::string& name, const Trajectory& t) {
		if (!t.empty()) writeTumTrajectory(run_folder.file(name), t);
		else run_folder.removeOnCommit(name);
	};
	writeOrRemove("odometry.txt", reader.odometry());
	writeOrRemove("gps_enu.txt", reader.gpsTrack());
	run_folder.removeOnCommit("run.json");  // the report's name before it had loops
	m_summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

	auto abs = [](const std::string& p) { return p.empty() ? p : fs::absolute(p).lexically_normal().string(); };
	const bool with_truth = !ground_truth.empty();
	writeTextFileAtomically(run_folder.file("report.json"), [&](std::ostream& o) {
		o << "{\n"
		  << "  \"tool\": \"placerec-detect\",\n"
		  << "  \"rawlog\": \"" << jsonEscape(abs(m_rawlog)) << "\",\n"
		  << "  \"config\": \"" << jsonEscape(abs(m_config)) << "\",\n"
		  << "  \"model\": \"" << jsonEscape(abs(m_model)) << "\",\n"
		  << "  \"ground_truth\": \"" << jsonEscape(abs(m_ground_truth)) << "\",\n"
		  << "  \"input_complete\": " << (drive.rawlog_break || drive.stopped ? "false" : "true") << ",\n"
		  << "  \"stopped\": " << (drive.stopped ? "true" : "false") << ",\n";
		if (drive.rawlog_break)
			o << "  \"input_break\": {\"kind\": \"" << drive.rawlog_break->kindName()
			  << "\", \"entry\": " << drive.rawlog_break->entry << ", \"byte\": " << drive.rawlog_break->byte
			  << ", \"reason\": \"" << jsonEscape(drive.rawlog_break->reason) << "\"},\n";
		o << "  \"frames\": " << drive.frames << ",\n"
		  << "  \"frames_with_lidar_and_stereo\": " << drive.frames_with_both << ",\n"
		  << "  \"lidar_only_frames\": " << drive.lidar_only_frames << ",\n"
		  << "  \"stereo_only_frames\": " << drive.camera_only_frames << ",\n"
		  << "  \"bad_observations_skipped\": " << drive.bad_observations << ",\n"
		  << "  \"frames_skipped\": " << drive.skipped_frames << ",\n"
		  << "  \"frames_not_taken\": " << drive.frames_not_taken << ",\n"
		  << "  \"frames_taken_without_odometry\": " << drive.frames_taken_without_odometry << ",\n"
		  << "  \"sweeps_motion_compensated\": " << drive.sweeps_motion_compensated << ",\n"
		  << "  \"sweeps_motion_unknown\": " << drive.sweeps_motion_unknown << ",\n"
		  << "  \"frames_with_ground_truth\": " << with_gt << ",\n"
		  << "  \"odometry_records\": " << drive.odometry_records << ",\n"
		  << "  \"gps_fixes\": " << drive.gps_fixes << ",\n"
		  << "  \"ignored_records\": " << drive.ignored_records << ",\n"
		  << "  \"fusion\": \"" << m_loop_options.fusion << "\",\n"
		  << "  \"streams\": [";
		for (size_t i = 0; i < m_summary.streams.size(); i++)
		{
			o << (i ? ",\n    " : "\n    ");
			writeCounts(o, m_summary.streams[i], with_truth);
		}
		o << "],\n  \"fused\": ";
		writeCounts(o, m_summary.fused, with_truth);
		o << ",\n  \"fabmap\": [";
		for (size_t i = 0; i < record_fabmap.size(); i++)
			o << (i ? ", " : "") << "{\"stream\": \"" << record_fabmap[i].stream << "\", \"queries\": " << record_fabmap[i].queries
			  << ", \"places\": " << record_fabmap[i].places << ", \"tentative_loops\": " << record_fabmap[i].tentative_loops
			  << ", \"unmatched_records\": " << record_fabmap[i].unmatched_records << "}";
		o << "],\n"
		  << "  \"pose_graph\": {\"chain\": \"" << spelled(graph.chain_source) << "\", \"nodes\": " << graph.graph.nodes()
		  << ", \"edges\": " << graph.graph.edges() << ", \"loop_edges\": " << graph.loop_edges
		  << ", \"bridged_edges\": " << graph.bridged_edges
		  << ", \"online_optimisations\": " << closer.onlineOptimisations()
		  << ", \"robust_loops\": \"" << spelled(m_graph_options.robust_loops) << "\""
		  << mrpt::format(", \"rounds\": %zu, \"loops_rejected\": %zu", optimisation.rounds, optimisation.loops_rejected)
		  << mrpt::format(", \"iterations\": %zu, \"squared_error_before\": %.6g, \"squared_error_after\": %.6g, "
						  "\"milliseconds\": %.1f}",
						  optimisation.iterations, optimisation.initial_squared_error,
						  optimisation.final_squared_error, optimisation.milliseconds);
		for (const auto& [name, e] : {std::pair{"trajectory_error_odometry", m_summary.error_odometry},
									  std::pair{"trajectory_error_optimized", m_summary.error_optimised}})
			if (e)
				o << ",\n  \"" << name << "\": "
				  << mrpt::format("{\"poses\": %zu, \"rmse_m\": %.4f, \"max_m\": %.4f}", e->poses, e->rmse_m, e->max_m);
		for (const auto& [name, e] : {std::pair{"relative_pose_error_odometry", m_summary.relative_odometry},
									  std::pair{"relative_pose_error_optimized", m_summary.relative_optimised}})
			if (e)
				o << ",\n  \"" << name << "\": "
				  << mrpt::format(
						 "{\"segments\": %zu, \"segment_m\": %.0f, \"translation_percent\": %.4f, "
						 "\"rotation_deg_per_100m\": %.4f}",
						 e->segments, e->segment_m, e->translation_percent, e->rotation_deg_per_100m);
		o << mrpt::format(",\n  \"seconds\": %.3f,\n  \"frames_per_second\": %.3f,\n", m_summary.seconds,
						  m_summary.seconds > 0 ? double(drive.frames) / m_summary.seconds : 0.0)
		  << mrpt::format("  \"first_frame_s\": %.6f,\n  \"last_frame_s\": %.6f\n", drive.first_frame_s, drive.last_frame_s)
		  << "}\n";
	});
	run_folder.commit();

	out << "placerec-detect: " << m_rawlog << "\n"
		<< mrpt::format("  frames            %zu (lidar+stereo %zu, lidar only %zu, stereo only %zu)\n",
						drive.frames, drive.frames_with_both, drive.lidar_only_frames, drive.camera_only_frames)
		<< mrpt::format("  time span         %.3f s\n", drive.last_frame_s - drive.first_frame_s)
		<< mrpt::format("  odometry records  %zu, GPS fixes %zu, ground truth for %zu frames\n",
						drive.odometry_records, drive.gps_fixes, with_gt);
	if (drive.rawlog_break)
		out << mrpt::format("  input             %s at entry %zu (byte %llu): frames up to there\n",
							drive.rawlog_break->kindName(), drive.rawlog_break->entry,
							static_cast<unsigned long long>(drive.rawlog_break->byte));
	if (drive.stopped)
		out << mrpt::format("  input             stopped by signal %d: frames up to there\n", StopSignals::signal());
	if (drive.bad_observations || drive.skipped_frames)
		out << mrpt::format("  skipped           %zu bad observations, %zu frames\n", drive.bad_observations,
							drive.skipped_frames);
	if (drive.frames_not_taken || drive.frames_taken_without_odometry)
		out << mrpt::format("  not taken         %zu frames (min_spacing_m %g, min_interval_s %g); %zu taken without odometry\n",
							drive.frames_not_taken, m_options.grouping.min_spacing_m, m_options.grouping.min_interval_s,
							drive.frames_taken_without_odometry);
	if (drive.sweeps_motion_unknown)
		out << mrpt::format("  sweeps            %zu compensated for the motion during them, %zu left as fired "
							"(no odometry over them)\n",
							drive.sweeps_motion_compensated, drive.sweeps_motion_unknown);
	for (const auto& f : record_fabmap)
		out << mrpt::format(
			"  FAB-MAP %-6s     %zu queries, %zu places, %zu tentative loops (p >= %.2f)%s\n", f.stream.c_str(),
			f.queries, f.places, f.tentative_loops, m_fabmap_options.loop_probability_threshold,
			f.unmatched_records ? mrpt::format(", %zu records matched no frame", f.unmatched_records).c_str() : "");
	if (detector)
	{
		out << "  stream  frames  places  tentative  accepted  rejected" << (with_truth ? "  true  false" : "") << "\n";
		auto line = [&](const StreamCounts& c) {
			out << mrpt::format("  %-6s  %6zu  %6zu  %9zu  %8zu  %8zu", c.stream.c_str(), c.frames, c.places,
								c.tentative_loops, c.accepted, c.rejected)
				<< (with_truth ? mrpt::format("  %4zu  %5zu", c.accepted_true, c.accepted_false) : "") << "\n";
		};
		for (const auto& c : m_summary.streams) line(c);
		line(m_summary.fused);
	}
	if (has_graph)
	{
		out << mrpt::format("  pose graph        %zu nodes (%s), %zu loop edges (%zu rejected by the robust loop closure); optimised in %zu iterations\n",
							graph.graph.nodes(), spelled(graph.chain_source), graph.loop_edges, optimisation.loops_rejected, optimisation.iterations);
		if (m_summary.error_odometry)
			out << mrpt::format("  trajectory error  %.3f m before loop closure, %.3f m after (RMS, %zu poses)\n",
								m_summary.error_odometry->rmse_m, m_summary.error_optimised->rmse_m,
								m_summary.error_optimised->poses);
		if (m_summary.relative_optimised && m_summary.relative_optimised->segments > 0)
			out << mrpt::format("  relative error    %.2f%% / %.3f deg per 100 m before loop closure, %.2f%% / %.3f after (%zu segments)\n",
								m_summary.relative_odometry->translation_percent,
								m_summary.relative_odometry->rotation_deg_per_100m,
								m_summary.relative_optimised->translation_percent,
								m_summary.relative_optimised->rotation_deg_per_100m, m_summary.relative_optimised->segments);
	}
	out << mrpt::format("  %.1f s, %.2f frames/s\n", m_summary.seconds,
						m_summary.seconds > 0 ? double(drive.frames) / m_summary.seconds : 0.0)
		<< "  wrote " << m_out_dir << "/{frames.csv,"
		<< (detector ? "loops.csv,candidates.csv,trajectory.png," : record_fabmap.empty() ? "" : "candidates.csv,")
		<< (has_graph ? "graph_*.graph,trajectory_*.txt," : "") << "report.json}\n";
	// A signal while the outputs were written let them finish; it still
	// tells the caller the run was stopped.
	return StopSignals::requested() ? stoppedExitStatus(StopSignals::signal()) : 0;
}

}  // namespace placerec
