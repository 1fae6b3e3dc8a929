/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/StreamWords.h>
#include <placerec/fabmap/FabMap.h>
#include <placerec/pipeline/LoopDetectionOptions.h>
#include <placerec/verify/GeometricVerifier.h>
#include <placerec/verify/PreparedScanCache.h>
#include <placerec/verify/ScanRefinement.h>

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

/** One of a tentative loop's hypotheses (LoopHypothesisRule) and what
 * the stream's own geometric verification made of it. */
struct LoopHypothesis
{
	size_t match_frame = 0;
	double probability = 0;	 ///< FAB-MAP's posterior of its place
	VerificationResult verification;
};

/** A tentative loop of one stream (FAB-MAP's best places reached the loop
 * threshold together) and what verification made of it: the chosen
 * hypothesis (the accepted one with the most inliers, else the first). */
struct StreamLoop
{
	size_t query_frame = 0, match_frame = 0;
	/** The hypotheses' summed posterior (the loop threshold applies to it). */
	double probability = 0;
	/** The chosen hypothesis: its rank among `hypotheses` (1: FAB-MAP's
	 * best), posterior and verification. After the scan refinement, when it
	 * succeeded, its transform and information replace the features' ones. */
	size_t rank = 1;
	VerificationResult verification;
	/** Every hypothesis verified: FAB-MAP's candidates, best first, then
	 * the neighbour hypotheses (LoopDetectionOptions::neighbourHypotheses)
	 * when none of those verified. */
	std::vector<LoopHypothesis> hypotheses;
	/** The first this many of `hypotheses` are FAB-MAP's candidates. */
	size_t fabmap_hypotheses = 0;
	/** What registering the scans said of the chosen hypothesis. The lidar
	 * stream's decision includes it; the video stream's is its features'
	 * alone (an accepted video loop keeps its own transform when the scans
	 * fail), and the fusion may use it (LoopDetectionOptions). */
	ScanCheck scan = ScanCheck::NotRun;
	double scan_overlap = 0;
	bool scanRefined() const { return scan == ScanCheck::Refined; }
	/** FAB-MAP's posterior of the chosen hypothesis's place. */
	double matchProbability() const { return hypotheses.at(rank - 1).probability; }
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
	/** Registering the scans of the stream's accepted hypotheses (its
	 * scan refinement, after verification). */
	double scan_ms = 0;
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
	/** In MRPT's optimiser's convention (core/PoseInformation.h). */
	mrpt::math::CMatrixDouble66 information;
	size_t inliers = 0;
	/** What the scans said of the estimate handed on. */
	ScanCheck scan = ScanCheck::NotRun;
};

struct FrameResult
{
	size_t frame = 0;
	double timestamp_s = 0;
	std::vector<StreamFrameResult> streams;	 ///< one per stream, in model order
	std::optional<FusedLoop> fused;
};

/** Fuses one frame's stream results (exposed for tests): `or` takes either
 * stream's accepted loop, the more probable where both have one (a video
 * loop whose scans were registered and contradict it is left out when
 * LoopDetectionOptions::fused_scan_check); `and` needs both, their match
 * frames one place (LoopDetectionOptions::and_max_distance_m by the two
 * verified transforms), and hands on one estimate, not an average: the
 * scan-refined one where there is one (both streams' refinements register
 * the same two scans: one measurement, its information counted once),
 * else the more probable stream's; `video` / `lidar` take that stream's
 * alone. */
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
	using Cloud = RegistrationScan;
	StreamFrameResult processStream(StreamState& s, const SensorFrame& frame) const;
	/** Chooses a tentative loop's hypothesis: the accepted ones by inliers,
	 * the first whose scans agree where the stream decides with its scans
	 * (lidar); the scans refine the video stream's choice where they can. */
	void chooseHypothesis(StreamLoop& loop, bool decides_with_scans, const Cloud* query) const;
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
	/** Their prepared scans, for the places refined against most recently. */
	std::unique_ptr<PreparedScanCache> m_prepared_scans;
	/** Each stream verifies with its own options (StreamState); these are
	 * the shared ones, for the scan refinement. */
	VerificationOptions m_verification;
	LoopDetectionOptions m_options;
};

}  // namespace placerec
