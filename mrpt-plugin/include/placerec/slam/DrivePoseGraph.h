/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <placerec/core/Trajectory.h>
#include <placerec/slam/PoseGraph.h>

#include <optional>
#include <vector>

namespace placerec
{
struct FusedLoop;

/** Where a drive graph's chain of consecutive edges comes from. */
enum class ChainSource
{
	/** Not yet known, or nothing to chain by (no odometry, no lidar). */
	None,
	/** The rawlog's odometry, interpolated at the frames' times. */
	Odometry,
	/** Consecutive scans' verified transforms, where the rawlog has no
	 * odometry. */
	LidarRegistration
};

/** How report.json and placerec-detect's summary spell a ChainSource. */
inline const char* spelled(ChainSource c)
{
	return c == ChainSource::Odometry ? "odometry" : c == ChainSource::LidarRegistration ? "lidar registration" : "none";
}

/** A drive's pose graph and where its chain came from. */
struct DrivePoseGraph
{
	PoseGraph graph;
	ChainSource chain_source = ChainSource::None;
	size_t chain_edges = 0, loop_edges = 0, loops_without_nodes = 0;
	/** Registration only: consecutive frames whose registration failed,
	 * bridged by the previous motion. */
	size_t bridged_edges = 0;
};

/** Grows a drive's pose graph as its frames and loops become known, for
 * the online loop closer and for the whole drive at once alike (one rule
 * for both, so the graph at the end of a drive is the one the complete
 * data gives).
 *
 * A frame gets its node once its pose cannot change any more: with
 * odometry, when the odometry read so far reaches a second past the frame
 * (kOdometryMaxGapS; Trajectory::poseNear then has every sample it will
 * use), and a frame the odometry does not cover within that second gets
 * none; without odometry, from the chained scan registrations. The chain's
 * source is fixed by the first frame placed: odometry when any has been
 * read, registration when the frames have run a second past the first one
 * with none read and some were registered. Each node's first estimate is
 * its chain pose; once the graph has been optimised, the last node's
 * estimate composed with the chain's step, so an online estimate stays
 * continuous. A loop becomes an edge once both its frames have nodes (a
 * loop whose frame got none is counted and dropped). */
class DrivePoseGraphBuilder
{
   public:
	explicit DrivePoseGraphBuilder(PoseGraphOptions options);

	/** The next frame (frames come in index order, from 0). */
	void addFrame(double timestamp_s);
	/** Frame `frame`'s registration against frame - 1 (T_{frame-1}_frame),
	 * or nullopt when it was tried and failed. Tried for every lidar frame
	 * while the drive has shown no odometry. */
	void setRegistration(size_t frame, const std::optional<mrpt::math::TPose3D>& T);
	void addLoop(const FusedLoop& loop);

	/** Places the frames whose pose is settled and adds the loops whose
	 * frames are placed; `complete`: `odometry` is the whole drive's and
	 * no frame will come (every frame is settled). Returns the loop edges
	 * added. */
	size_t update(const Trajectory& odometry, bool complete);

	/** Optimises the graph online (PoseGraph::optimise): the new loops'
	 * neighbourhoods, and the whole graph each time it has grown by
	 * PoseGraphOptions::online_whole_graph_growth since it was last
	 * optimised whole (so the cost over a drive stays proportional to its
	 * length); later nodes start from the optimised estimate. */
	PoseGraphOptimisation optimise();

	const DrivePoseGraph& graph() const { return m_out; }
	DrivePoseGraph release() { return std::move(m_out); }

   private:
	void place(size_t frame, const mrpt::math::TPose3D& chain_pose);

	DrivePoseGraph m_out;
	std::vector<double> m_times;
	std::vector<std::optional<mrpt::math::TPose3D>> m_registrations;
	std::vector<FusedLoop> m_pending_loops;
	/** Frames [0, m_settled) are settled: placed, or known to get no node. */
	size_t m_settled = 0;
	/** The last node placed and its chain pose. */
	std::optional<std::pair<size_t, mrpt::math::TPose3D>> m_last;
	/** Registration chain: the step last registered. */
	mrpt::math::TPose3D m_step;
	bool m_optimised = false;
	/** Nodes when the graph was last optimised whole. */
	size_t m_nodes_at_whole_optimisation = 0;
};

/** The whole drive's graph at once: `registrations[i]` T_{i-1}_i (empty
 * when it failed; the vector empty when none was tried), then one edge per
 * loop whose two frames have nodes. What DrivePoseGraphBuilder gives with
 * the complete odometry. */
DrivePoseGraph buildDrivePoseGraph(
	const std::vector<double>& frame_times, const Trajectory& odometry,
	const std::vector<std::optional<mrpt::math::TPose3D>>& registrations, const std::vector<FusedLoop>& loops,
	const PoseGraphOptions& options);

}  // namespace placerec
