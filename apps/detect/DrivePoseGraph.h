/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/Trajectory.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/slam/PoseGraph.h>

#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** The drive's pose graph before optimisation, and where its chain of
 * consecutive edges came from. */
struct DrivePoseGraph
{
	PoseGraph graph;
	/** "odometry" (the rawlog's), "lidar registration" (consecutive scans'
	 * verified transforms, where the rawlog has no odometry) or "none". */
	std::string chain_source;
	size_t chain_edges = 0, loop_edges = 0, loops_without_nodes = 0;
	/** Registration only: consecutive frames whose registration failed,
	 * bridged by the previous motion. */
	size_t bridged_edges = 0;
};

/** Nodes at the frames' times (`frame_times[i]` is frame i): the odometry
 * interpolated there (frames outside it get no node), or, with no
 * odometry, the chained registrations (`registrations[i]`: T_{i-1}_i,
 * empty when it failed). Then one edge per loop whose two frames have
 * nodes. */
DrivePoseGraph buildDrivePoseGraph(
	const std::vector<double>& frame_times, const Trajectory& odometry,
	const std::vector<std::optional<mrpt::math::TPose3D>>& registrations, const std::vector<FusedLoop>& loops,
	const PoseGraphOptions& options);

}  // namespace placerec
