/* Multi-sensor place recognition (placerec). */
#include "DetectApp.h"

#include "FabMapStage.h"

#include <mrpt/core/format.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/TumFile.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>

namespace placerec
{
namespace fs = std::filesystem;

std::string defaultSampleRawlog() { return shareDirectory() + "/sample/urban/drive.rawlog"; }

namespace
{
const char* kUsage =
	"usage: placerec-detect [--rawlog FILE] [--config FILE.ini] [--out DIR]\n"
	"                       [--ground-truth GT.txt] [--fabmap-video M.fabmap] [--fabmap-lidar M.fabmap]\n"
	"                       [--vocabulary-video video.voc] [--vocabulary-lidar lidar.voc] [--quiet]\n"
	"  --rawlog        drive to process (default: the bundled sample drive)\n"
	"  --config        INI configuration (default: share/placerec/config-ini/placerec.ini)\n"
	"  --out           run folder to write (default: placerec-run)\n"
	"  --ground-truth  TUM trajectory of the vehicle (default: RAWLOG_ground_truth.txt, else\n"
	"                  ground_truth.txt beside the rawlog, if present)\n"
	"  --fabmap-video, --fabmap-lidar  FAB-MAP model of a stream (placerec-train fabmap): runs\n"
	"                  FAB-MAP over the rawlog's appearance records, writes candidates.csv\n"
	"  --vocabulary-video, --vocabulary-lidar  a stream's vocabulary (placerec-train vocabulary):\n"
	"                  its appearance is computed from the frames (SIFT / VD-LSD words), not read\n";

std::string optionalNumber(const std::optional<double>& v, const char* fmt = "%.3f")
{
	return v ? mrpt::format(fmt, *v) : std::string();
}
}  // namespace

bool DetectApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(
		args,
		{"rawlog", "config", "out", "ground-truth", "fabmap-video", "fabmap-lidar", "vocabulary-video",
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
	m_fabmap_video = cl.get("fabmap-video");
	m_fabmap_lidar = cl.get("fabmap-lidar");
	m_vocabulary_video = cl.get("vocabulary-video");
	m_vocabulary_lidar = cl.get("vocabulary-lidar");
	if (!m_vocabulary_video.empty() && m_fabmap_video.empty())
		throw UsageError("--vocabulary-video needs --fabmap-video (the video FAB-MAP model)");
	if (!m_vocabulary_lidar.empty() && m_fabmap_lidar.empty())
		throw UsageError("--vocabulary-lidar needs --fabmap-lidar (the lidar FAB-MAP model)");
	if (m_ground_truth.empty())
	{
		// import-* name it after the rawlog; simulate writes one drive per
		// folder, its truth beside it.
		const std::string named = rawlogStem(m_rawlog) + "_ground_truth.txt";
		const std::string in_folder =
			(std::filesystem::path(m_rawlog).parent_path() / "ground_truth.txt").string();
		if (mrpt::system::fileExists(named))
			m_ground_truth = named;
		else if (mrpt::system::fileExists(in_folder))
			m_ground_truth = in_folder;
	}

	const auto cfg = openAppConfig(m_config);
	m_options.load(*cfg);
	m_fabmap_options.load(*cfg);
	m_vdlsd.load(*cfg);
	m_sift.load(*cfg);
	m_quantisation.load(*cfg);
	return true;
}

int DetectApp::run(std::ostream& out)
{
	// Input is checked before anything is written.
	if (!mrpt::system::fileExists(m_rawlog)) throw InputError(m_rawlog, "rawlog file does not exist");
	Trajectory ground_truth;
	if (!m_ground_truth.empty()) ground_truth = readTumTrajectory(m_ground_truth);
	// Each stream with a FAB-MAP model; with a vocabulary too, its words are
	// computed from the frames as they are read.
	std::vector<FabMapStage::Stream> fabmap_streams;
	std::vector<std::unique_ptr<StreamWords>> words;  // parallel to fabmap_streams
	for (const auto& [name, model, vocabulary] :
		 {std::tuple{"video", m_fabmap_video, m_vocabulary_video}, std::tuple{"lidar", m_fabmap_lidar, m_vocabulary_lidar}})
	{
		if (model.empty()) continue;
		fabmap_streams.push_back({name, std::make_shared<FabMapModel>(loadFabMapModel(model)), {}, {}});
		words.emplace_back();
		if (vocabulary.empty()) continue;
		words.back() = loadStreamWords(name, vocabulary, m_vdlsd, m_sift, m_quantisation);
		fabmap_streams.back().computed.emplace();
		fabmap_streams.back().computed_vocabulary_id = words.back()->vocabulary().id();
	}

	fs::create_directories(m_out_dir);
	const std::string frames_path = m_out_dir + "/frames.csv";
	AtomicOutputFile frames_file(frames_path);
	std::ofstream csv(frames_file.temporaryPath());
	if (!csv) throw std::runtime_error(frames_path + ": cannot open for writing");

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

	DriveReader reader(m_rawlog, m_options);
	ProgressBar progress("placerec-detect: reading " + fs::path(m_rawlog).filename().string());
	const DriveSummary summary = reader.read(
		[&](SensorFrame& f) {
			Row r{f.index, f.timestamp_s, 0, "", ""};
			if (f.lidar)
			{
				r.points = f.lidar->size();
				r.model = f.lidar->lidar_model;
			}
			if (f.stereo)
				r.image = mrpt::format("%dx%d", f.stereo->left.cols, f.stereo->left.rows);
			for (size_t k = 0; k < words.size(); k++)
				if (words[k])
					if (auto z = words[k]->appearance(f))
						fabmap_streams[k].computed->push_back({f.index, f.timestamp_s, std::move(*z)});
			rows.push_back(r);
		},
		[&](double fraction) {
			if (!m_quiet) progress.update(fraction, std::to_string(rows.size()) + " frames");
		});
	if (!m_quiet) progress.finish(std::to_string(rows.size()) + " frames");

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
	if (!csv) throw std::runtime_error(frames_path + ": write failed");

	// The FAB-MAP stage runs before frames.csv is committed: if it fails,
	// the run folder keeps the previous run's files untouched.
	std::vector<FabMapStreamSummary> fabmap;
	if (!fabmap_streams.empty())
	{
		std::vector<double> frame_times;
		for (const auto& r : rows) frame_times.push_back(r.t);
		const FabMapStage stage(fabmap_streams, m_fabmap_options, m_options.grouping.max_time_difference_s);
		fabmap = stage.run(m_rawlog, frame_times, m_out_dir + "/candidates.csv", m_quiet);
	}
	frames_file.commit();

	// Each optional output is written, or an earlier run's copy removed, so
	// the folder describes this run only.
	auto writeOrRemove = [&](const std::string& name, const Trajectory& t) {
		if (!t.empty()) writeTumTrajectory(m_out_dir + "/" + name, t);
		else fs::remove(m_out_dir + "/" + name);
	};
	writeOrRemove("odometry.txt", reader.odometry());
	writeOrRemove("gps_enu.txt", reader.gpsTrack());
	if (fabmap.empty()) fs::remove(m_out_dir + "/candidates.csv");

	auto abs = [](const std::string& p) { return p.empty() ? p : fs::absolute(p).lexically_normal().string(); };
	writeTextFileAtomically(m_out_dir + "/run.json", [&](std::ostream& o) {
		o << "{\n"
		  << "  \"tool\": \"placerec-detect\",\n"
		  << "  \"rawlog\": \"" << jsonEscape(abs(m_rawlog)) << "\",\n"
		  << "  \"config\": \"" << jsonEscape(abs(m_config)) << "\",\n"
		  << "  \"ground_truth\": \"" << jsonEscape(abs(m_ground_truth)) << "\",\n"
		  << "  \"frames\": " << summary.frames << ",\n"
		  << "  \"frames_with_lidar_and_stereo\": " << summary.frames_with_both << ",\n"
		  << "  \"lidar_only_frames\": " << summary.lidar_only_frames << ",\n"
		  << "  \"stereo_only_frames\": " << summary.camera_only_frames << ",\n"
		  << "  \"frames_with_ground_truth\": " << with_gt << ",\n"
		  << "  \"odometry_records\": " << summary.odometry_records << ",\n"
		  << "  \"gps_fixes\": " << summary.gps_fixes << ",\n"
		  << "  \"ignored_records\": " << summary.ignored_records << ",\n"
		  << "  \"fabmap\": [";
		for (size_t i = 0; i < fabmap.size(); i++)
			o << (i ? ", " : "") << "{\"stream\": \"" << fabmap[i].stream << "\", \"queries\": " << fabmap[i].queries
			  << ", \"places\": " << fabmap[i].places << ", \"tentative_loops\": " << fabmap[i].tentative_loops
			  << ", \"unmatched_records\": " << fabmap[i].unmatched_records << "}";
		o << "],\n"
		  << mrpt::format("  \"first_frame_s\": %.6f,\n  \"last_frame_s\": %.6f\n", summary.first_frame_s, summary.last_frame_s)
		  << "}\n";
	});

	out << "placerec-detect: " << m_rawlog << "\n"
		<< mrpt::format("  frames            %zu (lidar+stereo %zu, lidar only %zu, stereo only %zu)\n",
						summary.frames, summary.frames_with_both, summary.lidar_only_frames,
						summary.camera_only_frames)
		<< mrpt::format("  time span         %.3f s\n", summary.last_frame_s - summary.first_frame_s)
		<< mrpt::format("  odometry records  %zu, GPS fixes %zu, ground truth for %zu frames\n",
						summary.odometry_records, summary.gps_fixes, with_gt);
	for (const auto& f : fabmap)
		out << mrpt::format(
			"  FAB-MAP %-6s     %zu queries, %zu places, %zu tentative loops (p >= %.2f)%s\n", f.stream.c_str(),
			f.queries, f.places, f.tentative_loops, m_fabmap_options.loop_probability_threshold,
			f.unmatched_records ? mrpt::format(", %zu records matched no frame", f.unmatched_records).c_str() : "");
	out << "  frame  time_s      lidar_points  model   stereo\n";
	const size_t shown = std::min<size_t>(rows.size(), 10);
	for (size_t i = 0; i < shown; i++)
		out << mrpt::format("  %5zu  %-10.3f  %12zu  %-6s  %s\n", rows[i].index, rows[i].t, rows[i].points,
							rows[i].model.c_str(), rows[i].image.empty() ? "-" : rows[i].image.c_str());
	if (rows.size() > shown) out << "  ... (" << rows.size() - shown << " more in frames.csv)\n";
	out << "  wrote " << m_out_dir << "/{frames.csv," << (fabmap.empty() ? "" : "candidates.csv,") << "run.json}\n";
	return 0;
}

}  // namespace placerec
