/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/app/ShareDirectory.h>  // defaultModelPath()
#include <placerec/bow/QuantisationOptions.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>
#include <placerec/pipeline/LoopDetectionOptions.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/slam/DrivePoseGraph.h>
#include <placerec/slam/PoseGraphOptions.h>
#include <placerec/verify/VerificationOptions.h>

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** Counts of one stream (or of the fused loops) over a drive. */
struct StreamCounts
{
	std::string stream;
	size_t frames = 0;	///< frames with the stream's sensor
	size_t frames_without_features = 0;
	size_t places = 0, tentative_loops = 0, accepted = 0, rejected = 0;
	/** With ground truth: accepted loops that are true / false
	 * (LoopTruth::isTrue), and of the true ones the largest transform error. */
	size_t accepted_true = 0, accepted_false = 0;
	double max_translation_error_m = 0, max_rotation_error_deg = 0;
	/** Accepted loops whose query drove the match's place the other way
	 * (ground-truth headings more than 90 degrees apart). */
	size_t accepted_reverse = 0;
	std::map<std::string, size_t> rejected_by;	///< the gate that failed
	double features_ms = 0, fabmap_ms = 0, verification_ms = 0;
};

/** What a run found, for the report and for tests. */
struct DetectSummary
{
	DriveSummary drive;
	std::vector<StreamCounts> streams;	///< per stream, in model order
	StreamCounts fused;
	std::string fusion;
	ChainSource chain_source = ChainSource::None;
	size_t graph_nodes = 0, graph_edges = 0, loop_edges = 0;
	/** Optimisations of the graph while the drive was read
	 * (PoseGraphOptions::optimise_every_loops). */
	size_t online_optimisations = 0;
	std::optional<TrajectoryError> error_odometry, error_optimised;
	std::optional<RelativePoseError> relative_odometry, relative_optimised;
	double seconds = 0;
};

/** placerec-detect, the main job, as a class that tests drive directly:
 * initialize() parses the command line and loads the configuration and
 * model, run() reads the drive and writes the run folder.
 *
 * With a model (--model, default share/placerec/model/model.ini, or a
 * stream's --vocabulary-X with --fabmap-X) each frame goes through the
 * LoopDetector: both streams' features (in parallel), FAB-MAP, geometric
 * verification of every tentative loop and the fusion of the streams; the
 * accepted loops become edges of the drive's pose graph, which MRPT's
 * sparse Levenberg-Marquardt optimises. A stream given --fabmap-X alone
 * reads the rawlog's appearance records (FabMapStage.h: candidates only, no
 * verification).
 *
 * Run folder (StagedFolder: every file written in a staging folder, then
 * all renamed into place at the end, so a failed run leaves the earlier
 * run's folder whole):
 * - `frames.csv`: one row per frame (time, sensors present, lidar points and
 *   model, image size, odometry and ground-truth positions when known);
 * - `odometry.txt`, `gps_enu.txt`: the drive's motion records (TUM);
 * - `loops.csv` (LoopTables.h): every tentative loop of each stream and the
 *   fused loops, flushed as found into loops.csv.partial;
 * - `candidates.csv`: every query's FAB-MAP candidates;
 * - `graph_odometry.graph`, `graph_optimized.graph` (MRPT's text graph
 *   format) and `trajectory_odometry.txt`, `trajectory_optimized.txt` (TUM);
 * - `trajectory.png`: the drive from above with its loops;
 * - `report.json`: what was read, from where, counts per stream and fused,
 *   timings per stage and, with ground truth, the loops' truth and the
 *   trajectory error before and after loop closure. */
class DetectApp
{
   public:
	/** Returns false (and prints usage) for --help. Throws UsageError,
	 * OptionsError or InputError for bad arguments, configuration or files. */
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	/** Returns the process exit code. Warnings (frames skipped, a stream
	 * without its sensor) go to `warnings`, default std::cerr. */
	int run(std::ostream& out);
	int run(std::ostream& out, std::ostream& warnings);

	const std::string& rawlogPath() const { return m_rawlog; }
	const std::string& outputDirectory() const { return m_out_dir; }
	const std::string& modelPath() const { return m_model; }
	const DetectSummary& summary() const { return m_summary; }

   private:
	int runDrive(std::ostream& out, std::ostream& warnings);

	std::string m_rawlog, m_config, m_out_dir, m_ground_truth, m_model;
	std::string m_fabmap_video, m_fabmap_lidar, m_vocabulary_video, m_vocabulary_lidar;
	bool m_quiet = false;
	/** The ground truth was found beside the rawlog, not named by the user. */
	bool m_ground_truth_found = false;
	DriveReaderOptions m_options;
	FabMapOptions m_fabmap_options;
	VdLsdOptions m_vdlsd;
	SiftOptions m_sift;
	QuantisationOptions m_quantisation;
	VerificationOptions m_verification;
	LoopDetectionOptions m_loop_options;
	PoseGraphOptions m_graph_options;
	DetectSummary m_summary;
};

/** The sample drive in shareDirectory(). */
std::string defaultSampleRawlog();

}  // namespace placerec
