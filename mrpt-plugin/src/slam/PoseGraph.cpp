/* Multi-sensor place recognition (placerec). */
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/slam/PoseGraph.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace placerec
{
struct PoseGraph::Impl
{
	mrpt::graphs::CNetworkOfPoses3DInf graph;
	std::map<size_t, double> timestamps;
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
	m->graph.insertEdge(
		mrpt::graphs::TNodeID(match), mrpt::graphs::TNodeID(query),
		mrpt::poses::CPose3DPDFGaussianInf(mrpt::poses::CPose3D(T), info));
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

PoseGraphOptimisation PoseGraph::optimise()
{
	PoseGraphOptimisation out;
	out.initial_squared_error = squaredError();
	if (m->graph.nodes.size() < 2) return out;
	const auto t0 = std::chrono::steady_clock::now();
	mrpt::graphslam::TResultInfoSpaLevMarq info;
	mrpt::containers::yaml params = mrpt::containers::yaml::Map();
	params["max_iterations"] = size_t(m_options.max_iterations);
	mrpt::graphslam::optimize_graph_spa_levmarq(m->graph, info, nullptr, params);
	out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
	out.iterations = info.num_iters;
	out.final_squared_error = squaredError();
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
