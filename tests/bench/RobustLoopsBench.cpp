/* Multi-sensor place recognition (placerec). */
// The robust loop closure on drives placerec-detect has run: each run
// folder's graph_odometry.graph (the drive's nodes at the odometry, its
// odometry and loop edges) is optimised again with plain least squares and
// with each robust method, and the trajectories are scored against the
// drive's ground truth. A Markdown row per run and method: the trajectory
// error, the loops rejected (those the ground truth calls true among
// them), the rounds and the time.
//
//   build/bin/placerec_bench_robust_loops [--ini FILE] [--list] RUN GROUND_TRUTH [RUN GROUND_TRUTH...]
//
// The ini's [pose_graph] section sets everything but the method. --list
// prints, on stderr, each rejected loop against the ground truth and the
// odometry edges' squared errors at the true poses per component (x, y, z,
// rx, ry, rz; about one per edge each where the odometry noise is honest).
#include <mrpt/config/CConfigFile.h>
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/slam/PoseGraph.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace placerec;

namespace
{
/** A run folder as placerec-detect left it: graph_odometry.graph (the
 * drive's nodes at the odometry, its odometry and loop edges) and the
 * nodes' times (trajectory_odometry.txt, a pose per node in frame order).
 * An edge from a node to the next one is odometry, any other a loop. */
struct SavedRun
{
	mrpt::graphs::CNetworkOfPoses3DInf graph;
	std::map<size_t, double> timestamp_s;
	/** Each loop's T_match_query and information (as saved, already
	 * capped), by (match, query). */
	std::map<std::pair<size_t, size_t>, mrpt::poses::CPose3DPDFGaussianInf> loops;
	/** The odometry edges, by (from, to). */
	std::map<std::pair<size_t, size_t>, mrpt::poses::CPose3DPDFGaussianInf> odometry;
};

SavedRun readRun(const fs::path& run)
{
	SavedRun out;
	out.graph.loadFromTextFile((run / "graph_odometry.graph").string());
	const Trajectory stamps = readTumTrajectory((run / "trajectory_odometry.txt").string());
	if (out.graph.nodes.size() != stamps.size())
		throw std::runtime_error(
			run.string() + ": graph_odometry.graph has " + std::to_string(out.graph.nodes.size()) +
			" nodes, trajectory_odometry.txt " + std::to_string(stamps.size()) + " poses");
	std::map<size_t, size_t> next;
	size_t k = 0, previous = 0;
	for (const auto& [id, pose] : out.graph.nodes)
	{
		out.timestamp_s[id] = stamps.poses()[k].timestamp_s;
		if (k++ > 0) next[previous] = id;
		previous = id;
	}
	for (const auto& [ids, edge] : out.graph.edges)
	{
		const auto n = next.find(ids.first);
		auto& into = n != next.end() && n->second == ids.second ? out.odometry : out.loops;
		into[{ids.first, ids.second}] = edge;
	}
	return out;
}

/** The run's graph rebuilt as placerec-detect built it: odometry edges
 * with the options' noise, loops with their saved information. */
PoseGraph graphOf(const SavedRun& run, const PoseGraphOptions& options)
{
	PoseGraph g(options);
	for (const auto& [id, pose] : run.graph.nodes) g.addNode(id, run.timestamp_s.at(id), pose.asTPose());
	for (const auto& [ids, edge] : run.odometry)
		g.addOdometryEdge(ids.first, ids.second, edge.mean.asTPose());
	for (const auto& [ids, edge] : run.loops)
		g.addLoopEdge(ids.first, ids.second, edge.mean.asTPose(), edge.cov_inv);
	return g;
}

/** Each loop's squared error at the true poses, in the optimiser's
 * objective (its information as in the graph): what a loop as certain as
 * its information claims keeps under a 6-dof chi-square's quantiles. */
std::vector<double> squaredErrorsAtTruth(const SavedRun& run, const Trajectory& truth)
{
	std::vector<double> out;
	for (const auto& [ids, edge] : run.loops)
	{
		const auto pm = truth.interpolate(run.timestamp_s.at(ids.first), 1.0);
		const auto pq = truth.interpolate(run.timestamp_s.at(ids.second), 1.0);
		if (pm && pq) out.push_back(mrptEdgeSquaredError(*pm, *pq, edge.mean.asTPose(), edge.cov_inv));
	}
	std::sort(out.begin(), out.end());
	return out;
}

/** The odometry edges' squared errors at the true poses, per component of
 * MRPT's edge error (x, y, z, rx, ry, rz), in the noise the run's graph
 * was saved with. */
Vector6 odometrySquaredErrorsAtTruth(const SavedRun& run, const Trajectory& truth)
{
	Vector6 sum = Vector6::Zero();
	for (const auto& [ids, edge] : run.odometry)
	{
		const auto pi = truth.interpolate(run.timestamp_s.at(ids.first), 1.0);
		const auto pj = truth.interpolate(run.timestamp_s.at(ids.second), 1.0);
		if (!pi || !pj) continue;
		const Vector6 e = mrptEdgeError(*pi, *pj, edge.mean.asTPose());
		for (int k = 0; k < 6; k++) sum(k) += e(k) * e(k) * edge.cov_inv(k, k);
	}
	return sum;
}

double quantile(const std::vector<double>& sorted, double q)
{
	return sorted.empty() ? 0 : sorted[std::min(sorted.size() - 1, size_t(q * double(sorted.size())))];
}
}  // namespace

int main(int argc, char** argv)
{
	std::vector<std::string> args(argv + 1, argv + argc);
	PoseGraphOptions options;
	bool list = false;
	while (!args.empty() && (args[0] == "--list" || (args.size() >= 2 && args[0] == "--ini")))
	{
		if (args[0] == "--list")
		{
			list = true;
			args.erase(args.begin());
			continue;
		}
		mrpt::config::CConfigFile ini(args[1]);
		options.load(ini);
		args.erase(args.begin(), args.begin() + 2);
	}
	if (args.empty() || args.size() % 2 != 0)
	{
		std::fprintf(stderr, "usage: %s [--ini FILE] [--list] RUN GROUND_TRUTH [RUN GROUND_TRUTH...]\n", argv[0]);
		return 2;
	}
	std::printf(
		"| run | loops | chi2 at the truth: median, 90%%, largest | method | trajectory error | rejected (true "
		"among them) | rounds | ms |\n");
	std::printf("|---|---|---|---|---|---|---|---|\n");
	try
	{
		for (size_t a = 0; a < args.size(); a += 2)
		{
			const fs::path folder = args[a];
			const SavedRun run = readRun(folder);
			const Trajectory truth = readTumTrajectory(args[a + 1]);
			const auto chi2 = squaredErrorsAtTruth(run, truth);
			if (list)
			{
				const Vector6 odo = odometrySquaredErrorsAtTruth(run, truth);
				std::fprintf(
					stderr, "%s: odometry at the truth: %.0f %.0f %.0f %.0f %.0f %.0f\n", folder.c_str(), odo(0),
					odo(1), odo(2), odo(3), odo(4), odo(5));
			}
			for (const RobustLoops method : {RobustLoops::None, RobustLoops::DynamicCovarianceScaling})
			{
				PoseGraphOptions o = options;
				o.robust_loops = method;
				PoseGraph g = graphOf(run, o);
				const PoseGraphOptimisation r = g.optimise();
				const TrajectoryError ate = absoluteTrajectoryError(g.trajectory(), truth);
				size_t rejected = 0, rejected_true = 0;
				for (const LoopWeight& w : g.loopWeights())
				{
					if (!w.rejected) continue;
					rejected++;
					const LoopTruth t = loopAgainstGroundTruth(
						truth, run.timestamp_s.at(w.query), run.timestamp_s.at(w.match),
						run.loops.at({w.match, w.query}).mean.asTPose());
					if (t.isTrue()) rejected_true++;
					if (list)
						std::fprintf(
							stderr, "  rejected %zu -> %zu: weight %.3g, %.2f m / %.2f deg from the truth\n", w.match,
							w.query, w.weight, t.translation_error_m, t.rotation_error_deg);
				}
				std::printf(
					"| %s | %zu | %.0f, %.0f, %.0f | %s | %.3f m | %zu (%zu) | %zu | %.0f |\n", folder.c_str(),
					g.loopEdges(), quantile(chi2, 0.5), quantile(chi2, 0.9), chi2.empty() ? 0.0 : chi2.back(),
					spelled(method), ate.rmse_m, rejected, rejected_true, r.rounds, r.milliseconds);
			}
		}
	}
	catch (const std::exception& e)
	{
		std::fprintf(stderr, "%s\n", e.what());
		return 1;
	}
	return 0;
}
