/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPose3D.h>
#include <placerec/core/Trajectory.h>
#include <placerec/slam/PoseGraphOptions.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** What an optimisation did. */
struct PoseGraphOptimisation
{
	/** Levenberg-Marquardt iterations, over every robust round. */
	size_t iterations = 0;
	/** Optimisations run: 1 without robust loops, else until the loops'
	 * weights settle (PoseGraphOptions::robust_rounds at most). */
	size_t rounds = 0;
	/** The optimiser's objective before, with every loop at full weight,
	 * and after, as optimised: loops at their weights, rejected ones out. */
	double initial_squared_error = 0, final_squared_error = 0;
	/** Loops whose weight ended below PoseGraphOptions::loop_rejected_below. */
	size_t loops_rejected = 0;
	double milliseconds = 0;
};

/** How much of the graph an optimisation works on. */
enum class OptimisationScope
{
	/** The loops added since the last optimisation, each batch of them
	 * judged by moving only the nodes it can reach cheaply (the stretch
	 * since the last loop that closed and the neighbourhoods of its match
	 * frames); the rest of the graph stays where it was. What an online
	 * loop closer runs every few loops: its cost does not grow with the
	 * drive. Without robust loops, the whole graph. */
	NewLoops,
	/** The new loops as above, then every loop re-weighted and every node
	 * optimised together until the weights settle, and each rejected loop
	 * offered once more: the drive's solution. */
	WholeGraph
};

/** A loop edge's weight after optimisation: the scale of its information
 * the robust loop closure settled on (1: kept whole). */
struct LoopWeight
{
	size_t match = 0, query = 0;
	double weight = 1;
	bool rejected = false;
};

/** A drive's 3-D pose graph: an mrpt::graphs::CNetworkOfPoses3DInf with a
 * node per frame (node id = frame index, node pose T_world_vehicle), an
 * odometry edge between consecutive frames and an edge per accepted loop.
 * An edge i -> j holds T_i_j, pose j in frame i, with its 6x6 information
 * in MRPT's optimiser's convention (core/PoseInformation.h): a loop's edge
 * runs from the match frame to the query frame and holds T_match_query. The first node is
 * the graph's root, held fixed by the optimiser. */
class PoseGraph
{
   public:
	explicit PoseGraph(PoseGraphOptions options = {});
	~PoseGraph();
	PoseGraph(PoseGraph&&) noexcept;
	PoseGraph& operator=(PoseGraph&&) noexcept;

	/** Adds frame `frame` at `pose` (its initial estimate). */
	void addNode(size_t frame, double timestamp_s, const mrpt::math::TPose3D& pose);
	/** An edge from odometry: T_from_to with the information the options'
	 * odometry noise gives for the distance it spans. */
	void addOdometryEdge(size_t from, size_t to, const mrpt::math::TPose3D& T_from_to);
	/** An edge with its own information (a loop, or a registration). The
	 * information is capped by the options' loop_min_sigma_*. */
	void addLoopEdge(
		size_t match, size_t query, const mrpt::math::TPose3D& T_match_query,
		const mrpt::math::CMatrixDouble66& information);

	bool hasNode(size_t frame) const;
	/** A node's current estimate (as added, or as last optimised). */
	std::optional<mrpt::math::TPose3D> pose(size_t frame) const;
	size_t nodes() const;
	size_t edges() const;
	size_t loopEdges() const { return m_loop_edges; }
	const PoseGraphOptions& options() const { return m_options; }

	/** The optimiser's objective at the current node poses: the sum over
	 * the edges of e^T I e, e MRPT's edge error (mrptEdgeError). */
	double squaredError() const;
	/** Optimises the node poses with mrpt::graphslam::optimize_graph_spa_levmarq,
	 * loops weighted as PoseGraphOptions::robust_loops says. With robust
	 * loops, the loops added since the last call are judged in time order
	 * from the current estimate, a batch at a time, as an online loop
	 * closer would have met them: the nodes up to a batch's last frame are
	 * in play, the later ones follow their chain edges from it, and only
	 * the nodes near the batch move (the stretch since the last loop that
	 * closed, and PoseGraphOptions::robust_window_m travelled around each
	 * match frame). With OptimisationScope::WholeGraph every loop is then
	 * re-judged with every node free. Called once on a whole drive's graph,
	 * every loop is judged in time order from the odometry. */
	PoseGraphOptimisation optimise(OptimisationScope scope = OptimisationScope::WholeGraph);
	/** Every loop edge's weight, in the order they were added (all 1
	 * before optimise()). */
	std::vector<LoopWeight> loopWeights() const;

	/** The node poses in time order, as a trajectory. */
	Trajectory trajectory() const;
	/** MRPT's text graph format (VERTEX3 / EDGE3 lines, what `graph-slam
	 * --3d` reads), written to a temporary name and renamed. */
	void save(const std::string& path) const;

   private:
	struct Impl;
	std::unique_ptr<Impl> m;
	PoseGraphOptions m_options;
	size_t m_loop_edges = 0;

	/** Scales every loop's information by its weight (from its information
	 * as added); loops rejected or not yet admitted are out of the graph. */
	void applyLoopWeights();
	/** One run of MRPT's sparse Levenberg-Marquardt over every node, counted in `out`. */
	void levenbergMarquardt(PoseGraphOptimisation& out);
	/** One run over the `free` nodes only: the edges with an end among
	 * them and none beyond the nodes in play, the other ends held where
	 * they are. */
	void levenbergMarquardt(const std::vector<size_t>& free, PoseGraphOptimisation& out);
	/** Brings the nodes up to `last` into play: each one not yet in play
	 * is placed at the node before it composed with their chain edge, so
	 * the stretch follows wherever the last node in play was moved. */
	void bringIntoPlay(size_t last);
	/** The nodes a batch of loops may move: those in play from the query
	 * of the latest loop closed before the batch (less robust_window_m
	 * travelled) on, and those within robust_window_m travelled of each
	 * of the batch's match frames; never the root. */
	std::vector<size_t> nodesNear(const std::vector<size_t>& batch, const std::vector<double>& travelled) const;
	/** The loops the robust loop closure has not judged yet, in time order,
	 * in batches of PoseGraphOptions::robust_batch_loops (loop indices). */
	std::vector<std::vector<size_t>> admissionBatches() const;
	/** Admits a batch of loops and re-weights every admitted loop until
	 * the weights settle (dynamic covariance scaling, phi graduated from
	 * the batch's median chi-square). */
	void admitRobustly(const std::vector<size_t>& batch, PoseGraphOptimisation& out);
	/** Every loop re-weighted at the configured phi, every node free,
	 * until the weights settle. */
	void settleAllLoops(PoseGraphOptimisation& out);
	/** Dynamic covariance scaling rounds from `phi` (falling fourfold a
	 * round to the configured one) until the weights settle, moving the
	 * `free` nodes only (every node when null) and re-weighting the loops
	 * with an end among them. */
	void reweight(double phi, const std::vector<size_t>* free, PoseGraphOptimisation& out);
	/** Each rejected loop, offered once more alone at full weight at the
	 * settled estimate: kept if closing it raises the objective by no more
	 * than a 6-dof chi-square's 99% point. */
	void offerRejectedLoopsAgain(PoseGraphOptimisation& out);
	/** Each node's distance travelled from the first, along the current
	 * estimate, indexed by frame (NaN for a frame without a node). */
	std::vector<double> travelledDistances() const;
	/** Whether two loops (indices in the order added) between the same two stretches of the drive
	 * (their matches, and their queries, within
	 * PoseGraphOptions::robust_partner_chain_m of each other) agree: the
	 * cycle through both and the odometry between them closes within the
	 * 99% bound of the graph's loop floors and odometry noise. */
	bool corroborate(size_t loop_x, size_t loop_y, const std::vector<double>& travelled) const;
};

}  // namespace placerec
