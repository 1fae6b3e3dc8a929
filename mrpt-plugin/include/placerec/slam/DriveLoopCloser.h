/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/pipeline/LoopDetector.h>
#include <placerec/slam/DrivePoseGraph.h>

#include <memory>
#include <optional>
#include <vector>

namespace placerec
{
struct SensorFrame;

/** What the loop closer did with one frame. */
struct ClosedFrame
{
	/** The detector's result (none without a detector: the graph is the
	 * odometry's alone). */
	std::optional<FrameResult> detection;
	/** Loop edges that joined the online graph with this frame (a loop
	 * waits until both its frames have nodes). */
	size_t loop_edges_added = 0;
	/** Set when the online graph was optimised after this frame. */
	std::optional<PoseGraphOptimisation> optimised;
};

/** The online loop closer: frames in, loops and the corrected trajectory
 * out as they happen. Each frame goes through the LoopDetector (both
 * streams, FAB-MAP, verification, fusion); the frame becomes a node of the
 * drive's pose graph once its odometry pose is settled
 * (DrivePoseGraphBuilder), or, while the drive has shown no odometry, is
 * chained by registering its scan against the previous frame's; each
 * accepted loop becomes an edge, and the graph so far is optimised after
 * every PoseGraphOptions::optimise_every_loops new loop edges, so that
 * trajectory() is the best estimate while driving.
 *
 * At the end, finish() builds the graph of the whole drive from its
 * complete odometry and every loop, unoptimised: the same graph whatever
 * the online optimisations did (they start later nodes from their
 * estimate; the end's solution starts from the odometry). */
class DriveLoopCloser
{
   public:
	/** `detector` may be null (no model: the graph of the odometry alone).
	 * `registration`: the verification options that register consecutive
	 * scans where the drive has no odometry. */
	DriveLoopCloser(
		std::unique_ptr<LoopDetector> detector, const VerificationOptions& registration, PoseGraphOptions graph);
	~DriveLoopCloser();

	/** One frame, in index order. `odometry`: the drive's odometry read so
	 * far (DriveReader::odometrySoFar; empty while it has shown none). */
	ClosedFrame process(const SensorFrame& frame, const Trajectory& odometry);

	/** The online graph's node poses so far, in time order (optimised
	 * where an online optimisation has run, then moved on by the chain). */
	Trajectory trajectory() const;
	const DrivePoseGraph& onlineGraph() const;
	size_t onlineOptimisations() const { return m_online_optimisations; }
	/** Every loop accepted so far, in the order found. */
	const std::vector<FusedLoop>& loops() const { return m_loops; }
	const std::vector<double>& frameTimes() const { return m_times; }
	const LoopDetector* detector() const { return m_detector.get(); }

	/** After the last frame: the whole drive's graph from `odometry` (the
	 * complete one) and every loop, not optimised. */
	DrivePoseGraph finish(const Trajectory& odometry) const;

   private:
	std::unique_ptr<LoopDetector> m_detector;
	GeometricVerifier m_registration;
	PoseGraphOptions m_graph_options;
	std::optional<size_t> m_lidar_stream;
	std::vector<double> m_times;
	std::vector<std::optional<mrpt::math::TPose3D>> m_registrations;
	std::shared_ptr<const LocatedFeatures> m_previous_lidar;
	std::vector<FusedLoop> m_loops;
	DrivePoseGraphBuilder m_online;
	size_t m_edges_since_optimised = 0, m_online_optimisations = 0;
};

}  // namespace placerec
