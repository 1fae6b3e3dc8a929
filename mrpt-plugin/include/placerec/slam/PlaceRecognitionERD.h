/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/interfaces/CEdgeRegistrationDecider.h>
#include <placerec/core/FrameGrouper.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/DriveReader.h>
#include <placerec/pipeline/LoopDetector.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace placerec
{
class DriveLoopCloser;

/** A loop closer for MRPT's 3-D graph-SLAM engine (MRPT 2.5 ships none):
 * an edge-registration decider of CNetworkOfPoses3DInf that runs the
 * project's online loop closer (DriveLoopCloser, what placerec-detect
 * runs: the LoopDetector, and a pose graph of the frames corrected as the
 * loops come) on the drive's sensor frames and registers each accepted
 * (fused) loop as an edge between the engine's nodes.
 *
 * Observation-only rawlogs, grouped into frames by the rule DriveReader
 * uses (FrameGrouper: a scan and a stereo pair that are each other's
 * nearest within [frame_grouping] max_time_difference_s make one frame,
 * any other observation a frame alone), each frame handed on once the log
 * has moved past it (a sensor or odometry record 2 x that tolerance
 * later). The node
 * decider places nodes where it likes (CFixedIntervalsNRD: by odometry), so
 * each frame is anchored to the latest node by the odometry between the
 * node's time and the frame's, and a loop between frames q and m becomes
 * the edge node(m) -> node(q) holding
 * T_node(m)_frame(m) + T_match_query + T_frame(q)_node(q).
 *
 * Parameters (loadParams), section [PlaceRecognitionERD] of the engine's
 * configuration: `model` (a model manifest; default the installed one) and
 * `placerec_config` (the project's INI; default the installed one). */
class PlaceRecognitionERD
	: public mrpt::graphslam::deciders::CEdgeRegistrationDecider<mrpt::graphs::CNetworkOfPoses3DInf>
{
   public:
	PlaceRecognitionERD();
	~PlaceRecognitionERD() override;

	void loadParams(const std::string& config_file) override;
	void printParams() const override;
	bool updateState(
		mrpt::obs::CActionCollection::Ptr action, mrpt::obs::CSensoryFrame::Ptr observations,
		mrpt::obs::CObservation::Ptr observation) override;
	void getEdgesStats(std::map<std::string, int>* edge_types_to_num) const override;

	size_t framesProcessed() const { return m_frames; }
	/** The loop closer the frames go through (its loops, and its own graph
	 * of the frames, corrected online); null before loadParams. */
	const DriveLoopCloser* loopCloser() const;
	size_t loopsRegistered() const { return m_loops; }
	/** Accepted loops whose two frames hang from the same node: no edge. */
	size_t loopsOnOneNode() const { return m_loops_on_one_node; }
	/** The time a node was placed at (the root: the drive's first
	 * observation), for checking edges against ground truth; nullopt for a
	 * node this decider has not seen. */
	std::optional<double> nodeTime(mrpt::graphs::TNodeID node) const;

   private:
	void processFrame(const FrameSlots& frame);

	struct Parts;
	std::unique_ptr<Parts> m;
	size_t m_frames = 0, m_loops = 0, m_loops_on_one_node = 0;
};

}  // namespace placerec
