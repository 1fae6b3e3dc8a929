/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/eval/Evaluation.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** One hour of the lighting trial: the run at that hour driven against
 * the map of the map hour's run. */
struct LightingHour
{
	double hour = 0;
	size_t queries = 0;	 ///< frames of the hour's run with a map frame within reach
	/** Per column (video, lidar, OR): accepted loops to the map that are
	 * true / false, and the queries recalled. */
	struct Column
	{
		std::string name;
		size_t true_positives = 0, false_positives = 0, recalled = 0;
		double recall(size_t queries) const { return queries ? double(recalled) / double(queries) : 0; }
	};
	std::vector<Column> columns;
	const Column* column(const std::string& name) const;
};

/** placerec-trial urban|rural|lighting --out DIR: the paper's trials on
 * simulated drives, one command each, with the default (or a given)
 * model, which is trained on other drives.
 * - urban, rural: simulates the drive, runs placerec-detect at FAB-MAP
 *   threshold --sweep-from (by default the configuration's own, as a user
 *   runs it), then placerec-eval at the evaluation's threshold and across
 *   a sweep from --sweep-from up (DIR/eval/: table.md, threshold_sweep.md,
 *   plots);
 * - lighting: simulates the loop once an hour and once more at the map's
 *   time (11:59: its own drive, with its own sensor noise, so that the 12:00
 *   run is not a copy of the map), then for each hour runs the loop
 *   detector over the map's run followed by that hour's run, and
 *   counts the loops from the second run to the first: DIR/lighting.md,
 *   DIR/lighting.json and DIR/lighting.png (recall per hour, per stream).
 * Prints the paper's checks (zero false loops, OR at least the better
 * stream, lidar at night, reverse loops) with what was measured. */
class TrialApp
{
   public:
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

	/** After run(), for tests. */
	const Evaluation& evaluation() const { return m_evaluation; }
	const std::vector<LightingHour>& lighting() const { return m_lighting; }

   private:
	int runDriveTrial(std::ostream& out);
	int runLightingTrial(std::ostream& out);
	std::vector<std::string> simulationArgs(const std::string& out_dir) const;
	/** The lighting trial's query hours (--hours, default 9 to 21). */
	std::vector<double> lightingHours() const;

	std::string m_trial, m_out_dir, m_config, m_model;
	unsigned long m_seed = 0;
	double m_length_m = 0, m_sweep_from = 0, m_map_hour = 12;
	std::string m_hours, m_max_frames;
	bool m_quiet = false;
	Evaluation m_evaluation;
	std::vector<LightingHour> m_lighting;
};

}  // namespace placerec
