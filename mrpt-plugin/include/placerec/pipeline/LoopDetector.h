/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/StreamWords.h>
#include <placerec/fabmap/FabMap.h>
#include <placerec/pipeline/LoopDetectionOptions.h>
#include <placerec/verify/GeometricVerifier.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** One stream's trained parts: its bag of words and its FAB-MAP model. */
struct StreamModel
{
	std::shared_ptr<const StreamWords> words;
	std::shared_ptr<const FabMapModel> fabmap;

	const std::string stream() const { return words->features().stream(); }
};

/** A tentative loop of one stream (FAB-MAP's best place reached the loop
 * threshold) and what geometric verification made of it. */
struct StreamLoop
{
	size_t query_frame = 0, match_frame = 0;
	double probability = 0;
	/** After the scan refinement, when it ran: its transform and
	 * information replace the features' ones. */
	VerificationResult verification;
	bool scan_refined = false;
	double scan_overlap = 0;
};

/** What one stream did with a frame. */
struct StreamFrameResult
{
	std::string stream;
	/** False: the frame lacks the stream's sensor; nothing else is set. */
	bool has_sensor = false;
	size_t features = 0;
	/** The frame's located features (shared with the detector's map). */
	std::shared_ptr<const LocatedFeatures> located;
	FabMapStep step;
	/** The frame that created each candidate place, parallel to
	 * step.query.candidates. */
	std::vector<size_t> candidate_frames;
	std::optional<StreamLoop> loop;
	double features_ms = 0, fabmap_ms = 0, verification_ms = 0;
};

/** A loop handed to SLAM: the streams' verified loops fused as
 * LoopDetectionOptions::fusion says. */
struct FusedLoop
{
	size_t query_frame = 0, match_frame = 0;
	double probability = 0;
	/** "video", "lidar" or "video+lidar" (AND: both agreed). */
	std::string streams;
	mrpt::math::TPose3D T_match_query;
	/** MRPT's order (x, y, z, yaw, pitch, roll). */
	mrpt::math::CMatrixDouble66 information;
	size_t inliers = 0;
};

struct FrameResult
{
	size_t frame = 0;
	double timestamp_s = 0;
	std::vector<StreamFrameResult> streams;	 ///< one per stream, in model order
	std::optional<FusedLoop> fused;
};

/** Fuses one frame's stream results (exposed for tests): `or` takes either
 * stream's accepted loop, the more probable where both have one; `and`
 * needs both, their match frames within the tolerance, and averages the two
 * transforms (mean translation, rotation halfway along the arc) and adds
 * their information; `video` / `lidar` take that stream's alone. */
std::optional<FusedLoop> fuseStreamLoops(
	const std::vector<StreamFrameResult>& streams, const LoopDetectionOptions& options);

/** The online place recogniser: for each frame, every stream's features,
 * its FAB-MAP step (FAB-MAP 2.0's inverted index), the geometric
 * verification of its tentative loop against the located features of the
 * frame that created the matched place, and the fused result. The two
 * streams run on two threads when LoopDetectionOptions::parallel_streams.
 * An accepted loop between frames with lidar scans is refined by ICP of
 * the two scans (VerificationOptions::scan_refinement), and rejected when
 * the scans do not agree, or when the odometry says the two frames cannot
 * be that close (LoopDetectionOptions::odometry_gate_*).
 * Memory grows with the places only: a frame's located features and thinned
 * scan are kept when it becomes a new place. */
class LoopDetector
{
   public:
	/** Throws std::invalid_argument when a stream's FAB-MAP model is not of
	 * its vocabulary, or a stream appears twice. */
	LoopDetector(
		std::vector<StreamModel> streams, const FabMapOptions& fabmap, const VerificationOptions& verification,
		const LoopDetectionOptions& options);
	~LoopDetector();

	/** `odometry`: the frame's odometry pose, when the drive has odometry
	 * (for the odometry gate). Frames come in index order. */
	FrameResult process(const SensorFrame& frame, const std::optional<mrpt::math::TPose3D>& odometry = std::nullopt);

	std::vector<std::string> streams() const;
	const LoopDetectionOptions& options() const { return m_options; }
	/** Places in a stream's map. */
	size_t places(size_t stream) const;

   private:
	struct StreamState;
	using Cloud = std::vector<Eigen::Vector3f>;
	StreamFrameResult processStream(StreamState& s, const SensorFrame& frame) const;
	/** VerificationOptions::scan_refinement of an accepted loop. */
	void refineWithScans(StreamLoop& loop, const Cloud& query) const;
	/** LoopDetectionOptions::odometry_gate_* of an accepted loop. */
	void checkAgainstOdometry(StreamLoop& loop) const;

	/** Each frame's odometry pose and the distance driven up to it. */
	struct FrameMotion
	{
		bool known = false;
		mrpt::math::TPose3D pose;
		double distance_m = 0;
	};
	std::vector<FrameMotion> m_motion;
	std::vector<std::unique_ptr<StreamState>> m_streams;
	/** Thinned scans (vehicle frame) of the frames that created a place. */
	std::map<size_t, std::shared_ptr<const Cloud>> m_place_clouds;
	/** Each stream verifies with its own options (StreamState); these are
	 * the shared ones, for the scan refinement. */
	VerificationOptions m_verification;
	LoopDetectionOptions m_options;
};

}  // namespace placerec
