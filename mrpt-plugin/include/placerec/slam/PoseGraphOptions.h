/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How the optimiser treats loops that the rest of the graph contradicts. */
enum class RobustLoops
{
	/** Plain least squares: every loop keeps its information. */
	None,
	/** Dynamic covariance scaling (Agarwal et al., ICRA 2013), the loops
	 * admitted in time order: each loop's information is scaled by s^2,
	 * s = min(1, 2 phi / (phi + chi2)) at the current estimate,
	 * re-optimised until the scales settle. Loops enter robust_batch_loops
	 * at a time, phi graduated from the median chi-square of a batch's
	 * corroborated loops (those a neighbouring loop agrees with) at the
	 * estimate the earlier loops left, down to dcs_phi; a loop whose weight
	 * falls below loop_rejected_below leaves the graph for that round. A
	 * loop the odometry and the other loops contradict fades; consistent
	 * ones keep their full weight. */
	DynamicCovarianceScaling
};

/** How the INI file and report.json spell a RobustLoops. */
inline const char* spelled(RobustLoops r) { return r == RobustLoops::DynamicCovarianceScaling ? "dcs" : "none"; }

/** The pose graph of a drive: how much its odometry edges are trusted and
 * how MRPT's sparse Levenberg-Marquardt optimises it. */
struct PoseGraphOptions : public OptionsBase<PoseGraphOptions>
{
	static constexpr const char* kSection = "pose_graph";

	/** Odometry edge standard deviation: a constant part plus a part that
	 * grows with the distance travelled along the edge. */
	double odometry_sigma_m = 0.02;
	double odometry_sigma_per_m = 0.02;
	double odometry_sigma_deg = 0.1;
	double odometry_sigma_deg_per_m = 0.1;
	/** Loop edges: their information (from the verification's inliers)
	 * never claims a translation better than this, nor a rotation better
	 * than the angle below; a few dozen inliers must not outweigh the rest of
	 * the graph. */
	double loop_min_sigma_m = 0.05;
	double loop_min_sigma_deg = 0.2;
	int max_iterations = 100;
	/** Robust loop closure: the method, DCS's phi (the chi-square at which
	 * a loop's scale starts to fall below 1; 16.8 is the 99% point of a
	 * chi-square of 6 degrees of freedom, so a loop as consistent as its
	 * information says keeps its full weight), the most re-weighting
	 * rounds, and the weight (s^2) below which a loop is rejected. */
	RobustLoops robust_loops = RobustLoops::DynamicCovarianceScaling;
	double dcs_phi = 16.8;
	int robust_rounds = 20;
	double loop_rejected_below = 0.1;
	/** Robust loops are judged in time order, this many at a time (a
	 * batch's median chi-square sets its starting phi). */
	int robust_batch_loops = 10;
	/** Only loops corroborated by a neighbour (another loop whose match and
	 * query frames are each within this distance travelled of its own, and
	 * which closes a cycle with it) set a batch's scale. */
	double robust_partner_chain_m = 60;
	/** A batch of loops is judged moving only the nodes since the last
	 * loop that closed before it and those within this distance travelled
	 * of its match frames (and, before that stretch, this much more), so
	 * each batch costs what its neighbourhood costs, not the drive. */
	double robust_window_m = 60;
	/** Online (DriveLoopCloser): the drive's graph so far is optimised
	 * after every this many new loop edges, so the corrected trajectory is
	 * known while driving; 0: only at the end of the drive. The end's
	 * optimisation does not depend on it (it starts from the odometry). */
	int optimise_every_loops = 10;
	/** Online, those optimisations move the new loops' neighbourhoods;
	 * each time the graph has grown this many times over since it was
	 * last optimised whole, it is optimised whole (every node, every loop
	 * re-judged). */
	double online_whole_graph_growth = 2;

	template <class V>
	void visitFields(V& v)
	{
		v.real("odometry_sigma_m", odometry_sigma_m, 1e-6, 100.0, "metres");
		v.real("odometry_sigma_per_m", odometry_sigma_per_m, 0.0, 10.0, "metres per metre travelled");
		v.real("odometry_sigma_deg", odometry_sigma_deg, 1e-6, 90.0, "degrees");
		v.real("odometry_sigma_deg_per_m", odometry_sigma_deg_per_m, 0.0, 90.0, "degrees per metre travelled");
		v.real("loop_min_sigma_m", loop_min_sigma_m, 1e-6, 100.0, "metres");
		v.real("loop_min_sigma_deg", loop_min_sigma_deg, 1e-6, 90.0, "degrees");
		v.integer("max_iterations", max_iterations, 1, 100000, "Levenberg-Marquardt iterations");
		v.enumeration("robust_loops", robust_loops,
					  {{spelled(RobustLoops::None), RobustLoops::None},
					   {spelled(RobustLoops::DynamicCovarianceScaling), RobustLoops::DynamicCovarianceScaling}},
					  "robust loop closure");
		v.real("dcs_phi", dcs_phi, 1e-6, 1e6, "chi-square");
		v.integer("robust_rounds", robust_rounds, 1, 1000, "re-weighting rounds at most");
		v.real("loop_rejected_below", loop_rejected_below, 0.0, 1.0, "loop weight (information scale)");
		v.integer("robust_batch_loops", robust_batch_loops, 1, 1000000, "loops judged together");
		v.real("robust_partner_chain_m", robust_partner_chain_m, 0.0, 1e6, "metres travelled");
		v.real("robust_window_m", robust_window_m, 0.0, 1e6, "metres travelled");
		v.integer("optimise_every_loops", optimise_every_loops, 0, 1000000, "loop edges (online; 0: at the end only)");
		v.real("online_whole_graph_growth", online_whole_graph_growth, 1.0, 1e6, "times the graph's size");
	}
};

}  // namespace placerec
