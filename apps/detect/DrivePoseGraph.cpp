/* Multi-sensor place recognition (placerec). */
#include "DrivePoseGraph.h"

#include <mrpt/poses/CPose3D.h>

namespace placerec
{
DrivePoseGraph buildDrivePoseGraph(
	const std::vector<double>& times, const Trajectory& odometry,
	const std::vector<std::optional<mrpt::math::TPose3D>>& registrations, const std::vector<FusedLoop>& loops,
	const PoseGraphOptions& options)
{
	using mrpt::poses::CPose3D;
	DrivePoseGraph out{PoseGraph(options), "none"};
	std::optional<std::pair<size_t, CPose3D>> previous;
	auto chain = [&](size_t frame, const CPose3D& pose) {
		out.graph.addNode(frame, times[frame], pose.asTPose());
		if (previous)
		{
			out.graph.addOdometryEdge(previous->first, frame, (pose - previous->second).asTPose());
			out.chain_edges++;
		}
		previous = {frame, pose};
	};
	if (!odometry.empty())
	{
		out.chain_source = "odometry";
		// A frame more than a second from any odometry sample has no node.
		for (size_t i = 0; i < times.size(); i++)
			if (const auto p = odometry.poseNear(times[i], 1.0)) chain(i, CPose3D(*p));
	}
	else if (!registrations.empty() && !times.empty())
	{
		out.chain_source = "lidar registration";
		CPose3D pose, step;
		chain(0, pose);
		for (size_t i = 1; i < times.size(); i++)
		{
			if (i < registrations.size() && registrations[i]) step = CPose3D(*registrations[i]);
			else out.bridged_edges++;
			pose = pose + step;
			chain(i, pose);
		}
	}
	for (const auto& l : loops)
	{
		if (!out.graph.hasNode(l.match_frame) || !out.graph.hasNode(l.query_frame))
		{
			out.loops_without_nodes++;
			continue;
		}
		out.graph.addLoopEdge(l.match_frame, l.query_frame, l.T_match_query, l.information);
		out.loop_edges++;
	}
	return out;
}

}  // namespace placerec
