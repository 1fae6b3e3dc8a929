/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/DriveReader.h>
#include <placerec/verify/GeometricVerifier.h>

#include <mrpt/poses/CPose3D.h>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** placerec-match: verifies one pair of frames and says why they do or do
 * not match, for a user asking why a loop was (not) found:
 * - `--clouds QUERY MATCH`: two point-cloud files (KITTI .bin, PCD, PLY),
 *   lidar stream, the clouds' frame taken as the vehicle's;
 * - `--rawlog R --frames Q,M`: two frames of a rawlog by index (as
 *   placerec-detect numbers them), each stream the frames carry.
 * Prints, per stream, matches, inliers, residual, the decision and its
 * reason, and T_match_query. As in placerec-detect, the lidar stream needs
 * its own inlier count and an accepted pair with two scans is refined by
 * registering them ([verification] scan_refinement); the odometry gate,
 * which needs the drive, is not applied. With a simulated drive's ground
 * truth (`--truth`) it says how far each estimate is from the true
 * transform and which video inliers are the same scene point; `--draw`
 * writes the two left images with the video inliers. */
class MatchApp
{
   public:
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

	/** The per-stream results of the last run(), for tests. */
	struct StreamResult
	{
		std::string stream;
		size_t query_features = 0, match_features = 0;
		VerificationResult result;
	};
	const std::vector<StreamResult>& results() const { return m_results; }

   private:
	/** The stream's located features of a frame (it has the sensor). */
	LocatedFeatures located(const std::string& stream, const SensorFrame& frame) const;
	void report(std::ostream& out, const StreamResult& r) const;
	/** With --truth: the true T_match_query (the query's vehicle in the
	 * match's) from the ground truth at the two frames' times. */
	std::optional<mrpt::poses::CPose3D> trueMatchQuery(double query_s, double match_s) const;

	std::vector<std::string> m_clouds;
	std::string m_rawlog, m_config, m_truth, m_draw;
	Trajectory m_ground_truth;
	size_t m_query = 0, m_match = 0;
	DriveReaderOptions m_reading;
	VdLsdOptions m_vdlsd;
	SiftOptions m_sift;
	VerificationOptions m_verification;
	std::vector<StreamResult> m_results;
};

}  // namespace placerec
