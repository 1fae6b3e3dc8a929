/* Multi-sensor place recognition (placerec). */
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/slam/PoseGraph.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace placerec
{
struct PoseGraph::Impl
{
	using Graph = mrpt::graphs::CNetworkOfPoses3DInf;
	Graph graph;
	std::map<size_t, double> timestamps;
	/** A loop edge: where it sits in the graph while it is there
	 * (multimap iterators stay valid as other edges come and go), its
	 * ends, transform and information as added, its weight. */
	struct Loop
	{
		std::optional<Graph::edges_map_t::iterator> edge;
		mrpt::graphs::TNodeID match, query;
		mrpt::poses::CPose3D T;
		mrpt::math::CMatrixDouble66 information;
		double weight = 1;
	};
	std::vector<Loop> loops;

	bool rejected(const Loop& l, const PoseGraphOptions& o) const { return l.weight < o.loop_rejected_below; }

	double squaredErrorOf(const Loop& l) const
	{
		return mrptEdgeSquaredError(
			graph.nodes.at(l.match).asTPose(), graph.nodes.at(l.query).asTPose(), l.T.asTPose(), l.information);
	}
};

PoseGraph::PoseGraph(PoseGraphOptions options) : m(std::make_unique<Impl>()), m_options(std::move(options)) {}
PoseGraph::~PoseGraph() = default;
PoseGraph::PoseGraph(PoseGraph&&) noexcept = default;
PoseGraph& PoseGraph::operator=(PoseGraph&&) noexcept = default;

void PoseGraph::addNode(size_t frame, double timestamp_s, const mrpt::math::TPose3D& pose)
{
	if (m->graph.nodes.empty()) m->graph.root = mrpt::graphs::TNodeID(frame);
	m->graph.nodes[mrpt::graphs::TNodeID(frame)] = mrpt::poses::CPose3D(pose);
	m->timestamps[frame] = timestamp_s;
}

bool PoseGraph::hasNode(size_t frame) const { return m->graph.nodes.count(mrpt::graphs::TNodeID(frame)) > 0; }
std::optional<mrpt::math::TPose3D> PoseGraph::pose(size_t frame) const
{
	const auto it = m->graph.nodes.find(mrpt::graphs::TNodeID(frame));
	if (it == m->graph.nodes.end()) return std::nullopt;
	return it->second.asTPose();
}

size_t PoseGraph::nodes() const { return m->graph.nodes.size(); }
size_t PoseGraph::edges() const { return m->graph.edgeCount(); }

void PoseGraph::addOdometryEdge(size_t from, size_t to, const mrpt::math::TPose3D& T)
{
	const double dist = std::sqrt(T.x * T.x + T.y * T.y + T.z * T.z);
	// Drift in the edge's end frame (MRPT's convention), the same along
	// every axis.
	mrpt::math::CMatrixDouble66 info;
	info = odometryCovariance(
			   dist, m_options.odometry_sigma_m, m_options.odometry_sigma_per_m, m_options.odometry_sigma_deg,
			   m_options.odometry_sigma_deg_per_m)
			   .inverse();
	m->graph.insertEdge(
		mrpt::graphs::TNodeID(from), mrpt::graphs::TNodeID(to),
		mrpt::poses::CPose3DPDFGaussianInf(mrpt::poses::CPose3D(T), info));
}

void PoseGraph::addLoopEdge(
	size_t match, size_t query, const mrpt::math::TPose3D& T, const mrpt::math::CMatrixDouble66& information)
{
	if (!hasNode(match) || !hasNode(query))
		throw std::invalid_argument(
			"loop edge " + std::to_string(match) + " -> " + std::to_string(query) + " between frames not in the graph");
	// Cap the information: in units of the floors (S = diag of 1/floor), no
	// direction may claim more than one unit, i.e. better than the floor.
	Eigen::Matrix<double, 6, 1> s;
	const double st = m_options.loop_min_sigma_m, sr = m_options.loop_min_sigma_deg * M_PI / 180;
	s << st, st, st, sr, sr, sr;
	const Eigen::Matrix<double, 6, 6> scaled = s.asDiagonal() * information.asEigen() * s.asDiagonal();
	Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(0.5 * (scaled + scaled.transpose()));
	const Eigen::Matrix<double, 6, 1> capped = eig.eigenvalues().cwiseMax(1e-9).cwiseMin(1.0);
	const Eigen::Matrix<double, 6, 6> n = eig.eigenvectors() * capped.asDiagonal() * eig.eigenvectors().transpose();
	mrpt::math::CMatrixDouble66 info;
	info = s.cwiseInverse().asDiagonal() * n * s.cwiseInverse().asDiagonal();
	const mrpt::graphs::TNodeID from(match), to(query);
	const auto edge = m->graph.edges.insert({{from, to}, mrpt::poses::CPose3DPDFGaussianInf(mrpt::poses::CPose3D(T), info)});
	m->loops.push_back({edge, from, to, mrpt::poses::CPose3D(T), info, 1.0});
	m_loop_edges++;
}

double PoseGraph::squaredError() const
{
	// The optimiser's objective, not CNetworkOfPoses::chi2(): that one
	// compares (x, y, z, yaw, pitch, roll) in the world frame, a different
	// error from the one the information weighs.
	double sum = 0;
	for (const auto& [ids, edge] : m->graph.edges)
		sum += mrptEdgeSquaredError(
			m->graph.nodes.at(ids.first).asTPose(), m->graph.nodes.at(ids.second).asTPose(), edge.mean.asTPose(),
			edge.cov_inv);
	return sum;
}

void PoseGraph::applyLoopWeights()
{
	// A loop below the rejection line leaves the graph. Scaling it down is
	// not enough: MRPT's Levenberg-Marquardt accepts a step by the
	// unweighted sum of the edges' squared errors, so a far wrong loop,
	// however light, vetoes every step that does not bring its two places
	// together.
	for (auto& l : m->loops)
	{
		const bool rejected = m->rejected(l, m_options);
		if (rejected && l.edge)
		{
			m->graph.edges.erase(*l.edge);
			l.edge.reset();
		}
		else if (!rejected)
		{
			if (!l.edge)
				l.edge = m->graph.edges.insert(
					{{l.match, l.query}, mrpt::poses::CPose3DPDFGaussianInf(l.T, l.information)});
			(*l.edge)->second.cov_inv = l.information.asEigen() * l.weight;
		}
	}
}

PoseGraphOptimisation PoseGraph::optimise()
{
	PoseGraphOptimisation out;
	for (auto& l : m->loops) l.weight = 1;
	applyLoopWeights();
	out.initial_squared_error = squaredError();
	if (m->graph.nodes.size() < 2) return out;
	const auto t0 = std::chrono::steady_clock::now();
	mrpt::containers::yaml params = mrpt::containers::yaml::Map();
	params["max_iterations"] = size_t(m_options.max_iterations);
	// MRPT stops when the step is below e2 times the norm of all poses
	// stacked: on a drive of hundreds of poses hundreds of metres out, a
	// step of centimetres. Ours stop on the step itself.
	params["e2"] = 1e-8;
	auto levenbergMarquardt = [&] {
		mrpt::graphslam::TResultInfoSpaLevMarq info;
		mrpt::graphslam::optimize_graph_spa_levmarq(m->graph, info, nullptr, params);
		out.iterations += info.num_iters;
		out.rounds++;
	};
	const bool robust = m_options.robust_loops == RobustLoops::DynamicCovarianceScaling && !m->loops.empty();
	if (!robust)
		levenbergMarquardt();
	else
	{
		// Iteratively re-weighted, with phi graduated from the loops' median
		// chi-square at the initial estimate (the odometry) down to the
		// configured phi, fourfold a round. At the odometry a true loop is
		// off by the drift (metres) and a false one by the distance between
		// two unrelated places (tens of metres), so with phi at the median
		// (most loops are true) the false ones start faded and the estimate
		// moves towards the true ones before phi is tightened. Started at
		// the configured phi, every loop would fade together; started with
		// plain least squares, a single strong false loop folds the map
		// before any loop is judged.
		std::vector<double> chi2;
		for (const auto& l : m->loops) chi2.push_back(m->squaredErrorOf(l));
		std::nth_element(chi2.begin(), chi2.begin() + long(chi2.size() / 2), chi2.end());
		double phi = std::max(m_options.dcs_phi, chi2[chi2.size() / 2]);
		for (int round = 0; round < m_options.robust_rounds; round++)
		{
			double change = 0;
			for (auto& l : m->loops)
			{
				const double s = std::min(1.0, 2 * phi / (phi + m->squaredErrorOf(l)));
				change = std::max(change, std::abs(s * s - l.weight));
				l.weight = s * s;
			}
			const bool at_phi = phi <= m_options.dcs_phi;
			if (round > 0 && at_phi && change < 1e-3) break;
			applyLoopWeights();
			levenbergMarquardt();
			phi = std::max(m_options.dcs_phi, phi / 4);
		}
	}
	out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
	for (const auto& l : m->loops) out.loops_rejected += m->rejected(l, m_options) ? 1 : 0;
	// The objective as optimised: loops at their weights, rejected ones
	// out of the graph (and out of the saved optimised graph).
	out.final_squared_error = squaredError();
	return out;
}

std::vector<LoopWeight> PoseGraph::loopWeights() const
{
	std::vector<LoopWeight> out;
	for (const auto& l : m->loops)
		out.push_back({size_t(l.match), size_t(l.query), l.weight, m->rejected(l, m_options)});
	return out;
}

Trajectory PoseGraph::trajectory() const
{
	Trajectory t;
	for (const auto& [frame, stamp] : m->timestamps)
		t.append(stamp, m->graph.nodes.at(mrpt::graphs::TNodeID(frame)).asTPose());
	return t;
}

void PoseGraph::save(const std::string& path) const
{
	AtomicOutputFile file(path);
	try
	{
		m->graph.saveToTextFile(file.temporaryPath());
	}
	catch (const std::exception& e)
	{
		throw std::runtime_error(path + ": cannot write the graph (" + e.what() + ")");
	}
	file.commit();
}

}  // namespace placerec
