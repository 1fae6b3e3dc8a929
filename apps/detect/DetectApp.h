/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/bow/QuantisationOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** placerec-detect, the main job, as a class that tests drive directly:
 * initialize() parses the command line and loads the configuration, run()
 * reads the drive and writes the run folder.
 *
 * Run folder (each file written under a temporary name, then renamed):
 * - `frames.csv`: one row per frame (time, sensors present, lidar points and
 *   model, image size, odometry and ground-truth positions when known);
 * - `odometry.txt`, `gps_enu.txt`: the drive's motion records as TUM
 *   trajectories, when the rawlog has them;
 * - `candidates.csv`: with a FAB-MAP model for a stream (--fabmap-video,
 *   --fabmap-lidar), every query's candidates (FabMapStage.h), from the
 *   rawlog's appearance records, or with the stream's vocabulary
 *   (--vocabulary-video, --vocabulary-lidar) from the frames' SIFT / VD-LSD
 *   words;
 * - `run.json`: what was read, from where, with which configuration; the
 *   viewer and evaluator find the rawlog and ground truth through it.
 * The place-recognition stages add their outputs to the same folder. */
class DetectApp
{
   public:
	/** Returns false (and prints usage) for --help. Throws UsageError,
	 * OptionsError or InputError for bad arguments, configuration or files. */
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	/** Returns the process exit code. */
	int run(std::ostream& out);

	const std::string& rawlogPath() const { return m_rawlog; }
	const std::string& outputDirectory() const { return m_out_dir; }

   private:
	std::string m_rawlog, m_config, m_out_dir, m_ground_truth;
	std::string m_fabmap_video, m_fabmap_lidar, m_vocabulary_video, m_vocabulary_lidar;
	bool m_quiet = false;
	DriveReaderOptions m_options;
	FabMapOptions m_fabmap_options;
	VdLsdOptions m_vdlsd;
	SiftOptions m_sift;
	QuantisationOptions m_quantisation;
};

/** The sample drive in shareDirectory(). */
std::string defaultSampleRawlog();

}  // namespace placerec
