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
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

namespace placerec
{
namespace
{
/** The 99% point of a chi-square of 6 degrees of freedom. */
constexpr double kChi2Six99 = 16.81;

/** MRPT's sparse Levenberg-Marquardt's settings for `options`. */
mrpt::containers::yaml levenbergMarquardtParameters(const PoseGraphOptions& options)
{
	mrpt::containers::yaml params = mrpt::containers::yaml::Map();
	params["max_iterations"] = size_t(options.max_iterations);
	// MRPT stops when the step is below e2 times the norm of all poses
	// stacked: on a drive of hundreds of poses hundreds of metres out, a
	// step of centimetres. Ours stop on the step itself.
	params["e2"] = 1e-8;
	return params;
}
}  // namespace

struct PoseGraph::Impl
{
	using Graph = mrpt::graphs::CNetworkOfPoses3DInf;
	Graph graph;
	std::map<size_t, double> timestamps;
	/** The node poses as added. */
	Graph::global_poses_t initial;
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
		/** Judged by the robust loop closure at least once (with robust
		 * loops, a loop enters the graph in time order, in a batch of its
		 * neighbours in time; see optimise()). */
		bool admitted = false;
	};
	std::vector<Loop> loops;
	/** Each node's chain edge from the node before it: that node and
	 * T_before_node (odometry, or a registration). */
	std::map<mrpt::graphs::TNodeID, std::pair<mrpt::graphs::TNodeID, mrpt::poses::CPose3D>> chain;
	/** Robust loops: the last node in play. Loops judged so far end at or
	 * before it; later nodes are placed from it along their chain edges
	 * when a batch of loops reaches them. */
	std::optional<mrpt::graphs::TNodeID> in_play;

	bool rejected(const Loop& l, const PoseGraphOptions& o) const
	{
		return l.admitted && l.weight < o.loop_rejected_below;
	}
	bool inGraph(const Loop& l, const PoseGraphOptions& o) const { return l.admitted && !rejected(l, o); }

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
	m->initial[mrpt::graphs::TNodeID(frame)] = mrpt::poses::CPose3D(pose);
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
	m->chain[mrpt::graphs::TNodeID(to)] = {mrpt::graphs::TNodeID(from), mrpt::poses::CPose3D(T)};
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
	m->loops.push_back({edge, from, to, mrpt::poses::CPose3D(T), info, 1.0, false});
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
	// A loop below the rejection line, or not yet admitted, is out of the
	// graph. Scaling it down is
	// not enough: MRPT's Levenberg-Marquardt accepts a step by the
	// unweighted sum of the edges' squared errors, so a far wrong loop,
	// however light, vetoes every step that does not bring its two places
	// together.
	for (auto& l : m->loops)
	{
		const bool out = !m->inGraph(l, m_options);
		if (out && l.edge)
		{
			m->graph.edges.erase(*l.edge);
			l.edge.reset();
		}
		else if (!out)
		{
			if (!l.edge)
				l.edge = m->graph.edges.insert(
					{{l.match, l.query}, mrpt::poses::CPose3DPDFGaussianInf(l.T, l.information)});
			(*l.edge)->second.cov_inv = l.information.asEigen() * l.weight;
		}
	}
}

PoseGraphOptimisation PoseGraph::optimise(OptimisationScope scope)
{
	PoseGraphOptimisation out;
	const bool robust = m_options.robust_loops == RobustLoops::DynamicCovarianceScaling && !m->loops.empty();
	{
		// The objective with every loop at full weight.
		const auto saved = m->loops;
		for (auto& l : m->loops) l.weight = 1, l.admitted = true;
		applyLoopWeights();
		out.initial_squared_error = squaredError();
		if (robust)
		{
			for (size_t i = 0; i < m->loops.size(); i++)
				m->loops[i].weight = saved[i].weight, m->loops[i].admitted = saved[i].admitted;
			applyLoopWeights();
		}
	}
	if (m->graph.nodes.size() < 2) return out;
	const auto t0 = std::chrono::steady_clock::now();
	if (!robust)
		levenbergMarquardt(out);
	else
	{
		for (const auto& batch : admissionBatches()) admitRobustly(batch, out);
		// The nodes after the last loop follow it.
		bringIntoPlay(size_t(m->graph.nodes.rbegin()->first));
		if (scope == OptimisationScope::WholeGraph)
		{
			settleAllLoops(out);
			offerRejectedLoopsAgain(out);
		}
	}
	out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
	for (const auto& l : m->loops) out.loops_rejected += m->rejected(l, m_options) ? 1 : 0;
	// The objective as optimised: loops at their weights, rejected ones
	// out of the graph (and out of the saved optimised graph).
	out.final_squared_error = squaredError();
	return out;
}

void PoseGraph::levenbergMarquardt(PoseGraphOptimisation& out)
{
	mrpt::graphslam::TResultInfoSpaLevMarq info;
	mrpt::graphslam::optimize_graph_spa_levmarq(m->graph, info, nullptr, levenbergMarquardtParameters(m_options));
	out.iterations += info.num_iters;
	out.rounds++;
}

void PoseGraph::levenbergMarquardt(const std::vector<size_t>& free, PoseGraphOptimisation& out)
{
	using mrpt::graphs::TNodeID;
	if (free.empty() || !m->in_play) return;
	const TNodeID last = *m->in_play;
	const std::set<TNodeID> is_free(free.begin(), free.end());
	// The subgraph: every edge with a free end whose ends are both in play
	// (MRPT's optimiser holds the nodes outside the free set where they
	// are, but still walks every edge it is given).
	Impl::Graph sub;
	std::set<TNodeID> touched;
	const auto add = [&](const Impl::Graph::edges_map_t::value_type& e) {
		const auto [a, b] = e.first;
		if (a > last || b > last) return;
		sub.edges.insert(e);
		for (const TNodeID n : {a, b})
		{
			sub.nodes[n] = m->graph.nodes.at(n);
			if (is_free.count(n)) touched.insert(n);
		}
	};
	for (const TNodeID n : is_free)
	{
		// Edges from n: its chain edge to the next node, its loops as the
		// match; edges into n from a node held fixed.
		for (auto it = m->graph.edges.lower_bound({n, 0}); it != m->graph.edges.end() && it->first.first == n; ++it)
			add(*it);
		if (const auto c = m->chain.find(n); c != m->chain.end() && !is_free.count(c->second.first))
			for (auto [it, end] = m->graph.edges.equal_range({c->second.first, n}); it != end; ++it) add(*it);
	}
	for (const auto& l : m->loops)
		if (l.edge && is_free.count(l.query) && !is_free.count(l.match)) add(**l.edge);
	if (touched.empty()) return;
	mrpt::graphslam::TResultInfoSpaLevMarq info;
	mrpt::graphslam::optimize_graph_spa_levmarq(sub, info, &touched, levenbergMarquardtParameters(m_options));
	for (const TNodeID n : touched) m->graph.nodes[n] = sub.nodes.at(n);
	out.iterations += info.num_iters;
	out.rounds++;
}

void PoseGraph::bringIntoPlay(size_t last)
{
	using mrpt::graphs::TNodeID;
	if (!m->in_play)
	{
		// The first batch: the nodes are at their chain poses already.
		m->in_play = TNodeID(last);
		return;
	}
	for (auto it = m->graph.nodes.upper_bound(*m->in_play); it != m->graph.nodes.end() && it->first <= last; ++it)
		if (const auto c = m->chain.find(it->first); c != m->chain.end())
			it->second = m->graph.nodes.at(c->second.first) + c->second.second;
	m->in_play = std::max(*m->in_play, TNodeID(last));
}

std::vector<size_t> PoseGraph::nodesNear(const std::vector<size_t>& batch, const std::vector<double>& travelled) const
{
	// The stretch since the last loop that closed carries the drift the
	// batch's loops correct; their match frames' neighbourhoods may give a
	// little. The rest of the graph is held by its own loops.
	size_t first_query = std::numeric_limits<size_t>::max();
	for (size_t i : batch) first_query = std::min(first_query, size_t(m->loops[i].query));
	std::optional<size_t> closed;
	for (const auto& l : m->loops)
		if (m->inGraph(l, m_options) && size_t(l.query) <= first_query && (!closed || size_t(l.query) > *closed))
			closed = size_t(l.query);
	const double w = m_options.robust_window_m;
	const double tail_from = closed ? travelled[*closed] - w : -1e300;
	std::vector<std::pair<double, double>> around;
	for (size_t i : batch)
	{
		const double t = travelled[m->loops[i].match];
		around.emplace_back(t - w, t + w);
	}
	std::vector<size_t> out;
	for (const auto& [id, pose] : m->graph.nodes)
	{
		if (id > *m->in_play) break;
		if (id == m->graph.root) continue;
		const double t = travelled[id];
		bool near = t >= tail_from;
		for (size_t k = 0; k < around.size() && !near; k++) near = t >= around[k].first && t <= around[k].second;
		if (near) out.push_back(size_t(id));
	}
	return out;
}

std::vector<std::vector<size_t>> PoseGraph::admissionBatches() const
{
	// The loops not yet admitted, in time order (by the later frame, the
	// one the vehicle was at when the loop was found), in batches of
	// robust_batch_loops; a short last batch joins the one before, so no
	// batch is a lone loop that would set its own scale. With none to
	// admit, one empty batch re-judges the admitted loops.
	std::vector<size_t> pending;
	for (size_t i = 0; i < m->loops.size(); i++)
		if (!m->loops[i].admitted) pending.push_back(i);
	std::sort(pending.begin(), pending.end(), [&](size_t a, size_t b) {
		const auto& la = m->loops[a];
		const auto& lb = m->loops[b];
		return std::tie(la.query, la.match, a) < std::tie(lb.query, lb.match, b);
	});
	const size_t n = size_t(std::max(1, m_options.robust_batch_loops));
	std::vector<std::vector<size_t>> batches;
	for (size_t i = 0; i < pending.size(); i += n)
		batches.emplace_back(pending.begin() + long(i), pending.begin() + long(std::min(pending.size(), i + n)));
	if (batches.size() > 1 && batches.back().size() < (n + 1) / 2)
	{
		batches[batches.size() - 2].insert(
			batches[batches.size() - 2].end(), batches.back().begin(), batches.back().end());
		batches.pop_back();
	}
	if (batches.empty()) batches.emplace_back();
	return batches;
}

void PoseGraph::offerRejectedLoopsAgain(PoseGraphOptimisation& out)
{
	// A true loop that no other loop corroborates (the only one found
	// between two stretches of the drive) fades when it is judged at an
	// estimate that has not closed it yet, and once out of the graph the
	// estimate never moves towards it. Offered again, alone, at full
	// weight: kept if closing it raises the objective by no more than the
	// 99% point of a 6-dof chi-square, the innovation test of one more
	// 6-dof measurement: the odometry and the other loops absorb it within
	// their noise. A false loop between places tens of metres apart costs
	// the graph far more than that wherever loops or the odometry hold it.
	for (auto& l : m->loops)
	{
		if (!m->rejected(l, m_options)) continue;
		const double before = squaredError();
		const auto poses = m->graph.nodes;
		const double weight = l.weight;
		l.weight = 1;
		applyLoopWeights();
		levenbergMarquardt(out);
		if (squaredError() - before <= kChi2Six99) continue;
		// MRPT's Levenberg-Marquardt accepts a step only if it lowers the
		// unweighted sum of squared edge errors, so from an estimate that
		// left the loop open it often cannot take the first step that closes
		// it; from the initial estimate, with every edge far off, it can.
		m->graph.nodes = m->initial;
		levenbergMarquardt(out);
		if (squaredError() - before <= kChi2Six99) continue;
		l.weight = weight;
		applyLoopWeights();
		m->graph.nodes = poses;
	}
}

std::vector<double> PoseGraph::travelledDistances() const
{
	std::vector<double> out;
	if (m->graph.nodes.empty()) return out;
	out.assign(size_t(m->graph.nodes.rbegin()->first) + 1, std::numeric_limits<double>::quiet_NaN());
	double sum = 0;
	const mrpt::poses::CPose3D* previous = nullptr;
	for (const auto& [id, pose] : m->graph.nodes)
	{
		if (previous) sum += pose.distanceTo(*previous);
		out[size_t(id)] = sum;
		previous = &pose;
	}
	return out;
}

bool PoseGraph::corroborate(size_t loop_x, size_t loop_y, const std::vector<double>& travelled) const
{
	const Impl::Loop& x = m->loops[loop_x];
	const Impl::Loop& y = m->loops[loop_y];
	// Loops a -> b and c -> d with b near d and a near c: the cycle a -> b
	// (loop x), b -> d, d -> c (loop y backwards), c -> a closes if both
	// loops are true, whatever the drift, since it runs through the
	// odometry only between near frames (the current estimate there).
	const auto chain = [&](size_t from, size_t to) { return std::abs(travelled[to] - travelled[from]); };
	const double l_match = chain(x.match, y.match), l_query = chain(x.query, y.query);
	if (l_match > m_options.robust_partner_chain_m || l_query > m_options.robust_partner_chain_m) return false;
	const auto& nodes = m->graph.nodes;
	const mrpt::poses::CPose3D T_b_d = nodes.at(y.query) - nodes.at(x.query);
	const mrpt::poses::CPose3D T_a_c_by_loops = x.T + T_b_d + (-y.T);
	const Vector6 e = mrptEdgeError(nodes.at(x.match).asTPose(), nodes.at(y.match).asTPose(), T_a_c_by_loops.asTPose());
	// Isotropic variances: both loops at the graph's floors, each chain as
	// its odometry edges would be over that length in steps of the mean
	// length, its rotation's random walk swinging the far end's position.
	const double st = m_options.loop_min_sigma_m, sr = m_options.loop_min_sigma_deg * M_PI / 180;
	double var_t = 2 * st * st, var_r = 2 * sr * sr;
	for (const auto& [length, steps] : {std::pair{l_match, std::abs(long(y.match) - long(x.match))},
										std::pair{l_query, std::abs(long(y.query) - long(x.query))}})
	{
		if (steps == 0) continue;
		const Matrix6 step = odometryCovariance(
			length / double(steps), m_options.odometry_sigma_m, m_options.odometry_sigma_per_m,
			m_options.odometry_sigma_deg, m_options.odometry_sigma_deg_per_m);
		var_t += double(steps) * step(0, 0) + double(steps) * step(3, 3) * length * length / 3;
		var_r += double(steps) * step(3, 3);
	}
	return e.head<3>().squaredNorm() / var_t + e.tail<3>().squaredNorm() / var_r <= kChi2Six99;
}

void PoseGraph::admitRobustly(const std::vector<size_t>& batch, PoseGraphOptimisation& out)
{
	// Dynamic covariance scaling as iteratively re-weighted rounds, phi
	// graduated from the new loops' median chi-square at the current
	// estimate down to the configured phi, fourfold a round; every loop
	// admitted so far with an end among the nodes that move is re-weighted
	// at each round's phi, so one rejected earlier comes back once the
	// estimate agrees with it.
	//
	// Why in time order: at the estimate the earlier loops left, a new
	// true loop is off by the drift since the last loop closed (centimetres
	// to metres) and a false one by the distance between two unrelated
	// places (tens of metres), so with phi at the batch's median (most
	// loops are true) the false ones start faded. Judged all at once at
	// the odometry, loops late in a drive that drifted tens of metres sit
	// far above the whole drive's median and fade with the false ones,
	// never to return. Started at the configured phi, every loop off by
	// drift would fade together; started with plain least squares, a single
	// strong false loop folds the map before any loop is judged.
	//
	// Only loops a neighbour corroborates set the scale: in a stretch of
	// the drive where no true loop was found, a batch may hold false loops
	// alone, and its median would then be a false loop's.
	//
	// Only the batch's neighbourhood moves (nodesNear): the loops judged
	// before it settled the rest, and an online closer must not pay for
	// the whole drive at every batch.
	if (batch.empty()) return;
	size_t last_query = 0;
	for (size_t i : batch) last_query = std::max(last_query, size_t(m->loops[i].query));
	bringIntoPlay(last_query);
	double phi = m_options.dcs_phi;
	const auto travelled = travelledDistances();
	const std::vector<size_t> free = nodesNear(batch, travelled);
	{
		// A loop's partners: the loops in the graph and the batch's others.
		std::vector<bool> partner(m->loops.size());
		for (size_t j = 0; j < m->loops.size(); j++) partner[j] = m->inGraph(m->loops[j], m_options);
		for (size_t j : batch) partner[j] = true;
		std::vector<double> chi2;
		for (size_t i : batch)
		{
			bool corroborated = false;
			for (size_t j = 0; j < m->loops.size() && !corroborated; j++)
				corroborated = j != i && partner[j] && corroborate(i, j, travelled);
			if (corroborated) chi2.push_back(m->squaredErrorOf(m->loops[i]));
		}
		if (!chi2.empty())
		{
			std::nth_element(chi2.begin(), chi2.begin() + long(chi2.size() / 2), chi2.end());
			phi = std::max(phi, chi2[chi2.size() / 2]);
		}
		for (size_t i : batch) m->loops[i].admitted = true;
	}
	reweight(phi, &free, out);
}

void PoseGraph::settleAllLoops(PoseGraphOptimisation& out)
{
	reweight(m_options.dcs_phi, nullptr, out);
	// MRPT's Levenberg-Marquardt accepts a step only if it lowers the
	// unweighted sum of squared edge errors, so from the estimate the
	// batches left (each closed with the rest of the graph held) it can
	// stop short of the weighted optimum; from the nodes' first estimates,
	// every edge far off, it often gets further. Kept if it does.
	const double settled = squaredError();
	const auto poses = m->graph.nodes;
	m->graph.nodes = m->initial;
	levenbergMarquardt(out);
	if (squaredError() >= settled) m->graph.nodes = poses;
}

void PoseGraph::reweight(double phi, const std::vector<size_t>* free, PoseGraphOptimisation& out)
{
	// Loops with both ends held fixed keep their weights: their error
	// cannot change.
	std::vector<char> moves;
	if (free)
	{
		moves.assign(size_t(m->graph.nodes.rbegin()->first) + 1, 0);
		for (size_t n : *free) moves[n] = 1;
	}
	for (int round = 0; round < m_options.robust_rounds; round++)
	{
		double change = 0;
		for (auto& l : m->loops)
		{
			if (!l.admitted || (free && !moves[l.match] && !moves[l.query])) continue;
			const double s = std::min(1.0, 2 * phi / (phi + m->squaredErrorOf(l)));
			change = std::max(change, std::abs(s * s - l.weight));
			l.weight = s * s;
		}
		const bool at_phi = phi <= m_options.dcs_phi;
		if (round > 0 && at_phi && change < 1e-3) break;
		applyLoopWeights();
		if (free)
			levenbergMarquardt(*free, out);
		else
			levenbergMarquardt(out);
		phi = std::max(m_options.dcs_phi, phi / 4);
	}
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
	// MRPT's saveToTextFile does not check its writes: a full disk would
	// leave a truncated graph under the final name.
	writeTextFileAtomically(path, [&](std::ostream& o) { m->graph.writeAsText(o); });
}

}  // namespace placerec
