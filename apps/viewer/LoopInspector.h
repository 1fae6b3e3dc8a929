/* Multi-sensor place recognition (placerec). */
#pragma once
// The evidence for one loop, as the paper's figures 5 to 8 show it: the two
// left images with the inlier matches, the two clouds from above and the
// query's moved onto the match, and the verification's numbers. No
// wxWidgets here: the picture is an OpenCV image the window displays.

#include <placerec/eval/RunFolder.h>
#include <placerec/io/DriveReader.h>
#include <placerec/verify/GeometricVerifier.h>

#include <optional>
#include <string>

namespace cv
{
class Mat;
}

namespace placerec
{
/** The two frames of a loop, read from the rawlog, and the video stream's
 * verification re-run on them (for its inlier matches). */
struct LoopEvidence
{
	const RunLoop* loop = nullptr;	///< none: one frame (the timeline's), in `query`
	std::optional<SensorFrame> query, match;
	std::optional<VerificationResult> video;  ///< with inlier_pairs
	LocatedFeatures query_video, match_video;
	/** Why images or clouds are missing, empty when all is there. */
	std::string unavailable;
};

/** Reads frames `loop.query_frame` and `loop.match_frame` of `rawlog` (as
 * placerec-detect numbers them, with the run's configuration) and re-runs
 * the video verification. Never throws: a missing or bad rawlog is said in
 * `unavailable`. */
LoopEvidence gatherLoopEvidence(const RunLoop& loop, const std::string& rawlog, const std::string& config);

/** One frame of the rawlog (the timeline's), with no loop. */
LoopEvidence gatherFrameEvidence(size_t frame, const std::string& rawlog, const std::string& config);

/** Draws the inspector (8-bit BGR, width x height): two images with inlier
 * matches on top, three clouds from above (query, match, query moved by
 * T_match_query onto the match) below, the verification's numbers last. */
void drawLoopInspector(const LoopEvidence& evidence, int width, int height, cv::Mat& image);

}  // namespace placerec
