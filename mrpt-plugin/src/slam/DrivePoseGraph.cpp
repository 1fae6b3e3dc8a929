/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/DriveReader.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/slam/DrivePoseGraph.h>

namespace placerec
{
using mrpt::poses::CPose3D;

DrivePoseGraphBuilder::DrivePoseGraphBuilder(PoseGraphOptions options) : m_out{PoseGraph(std::move(options))} {}

void DrivePoseGraphBuilder::addFrame(double timestamp_s) { m_times.push_back(timestamp_s); }

void DrivePoseGraphBuilder::setRegistration(size_t frame, const std::optional<mrpt::math::TPose3D>& T)
{
	if (m_registrations.size() <= frame) m_registrations.resize(frame + 1);
	m_registrations[frame] = T;
}

void DrivePoseGraphBuilder::addLoop(const FusedLoop& loop) { m_pending_loops.push_back(loop); }

void DrivePoseGraphBuilder::place(size_t frame, const mrpt::math::TPose3D& chain_pose)
{
	// Before any optimisation a node starts at its chain pose (the whole
	// drive's graph is then the odometry's); after one, at the last node's
	// optimised estimate moved by the chain's step.
	mrpt::math::TPose3D estimate = chain_pose;
	if (m_last && m_optimised)
		estimate = (CPose3D(*m_out.graph.pose(m_last->first)) + (CPose3D(chain_pose) - CPose3D(m_last->second))).asTPose();
	m_out.graph.addNode(frame, m_times[frame], estimate);
	if (m_last)
	{
		m_out.graph.addOdometryEdge(m_last->first, frame, (CPose3D(chain_pose) - CPose3D(m_last->second)).asTPose());
		m_out.chain_edges++;
	}
	m_last = {frame, chain_pose};
}

size_t DrivePoseGraphBuilder::update(const Trajectory& odometry, bool complete)
{
	if (m_out.chain_source == ChainSource::None && m_settled < m_times.size())
	{
		// Registration only once the frames have run a second past the
		// first unplaced one without odometry: it usually comes just after
		// the sensors in a rawlog.
		const bool waited = complete || m_times.back() > m_times[m_settled] + kOdometryMaxGapS;
		if (!odometry.empty())
			m_out.chain_source = ChainSource::Odometry;
		else if (waited && !m_registrations.empty())
			m_out.chain_source = ChainSource::LidarRegistration;
		else if (complete)
			m_settled = m_times.size();	 // nothing chains these frames
	}
	if (m_out.chain_source == ChainSource::Odometry)
	{
		const double reached = odometry.empty() ? -1e300 : odometry.poses().back().timestamp_s;
		for (; m_settled < m_times.size(); m_settled++)
		{
			const double t = m_times[m_settled];
			if (!complete && reached < t + kOdometryMaxGapS) break;
			// A frame more than a second from any odometry sample has no node.
			if (const auto p = odometry.poseNear(t, kOdometryMaxGapS)) place(m_settled, *p);
		}
	}
	else if (m_out.chain_source == ChainSource::LidarRegistration)
		for (; m_settled < m_times.size(); m_settled++)
		{
			if (!m_last)
			{
				place(m_settled, mrpt::math::TPose3D());
				continue;
			}
			const size_t i = m_settled;
			if (i < m_registrations.size() && m_registrations[i])
				m_step = *m_registrations[i];
			else
				m_out.bridged_edges++;
			place(i, (CPose3D(m_last->second) + CPose3D(m_step)).asTPose());
		}

	size_t added = 0;
	std::vector<FusedLoop> waiting;
	for (const auto& l : m_pending_loops)
	{
		if (std::max(l.match_frame, l.query_frame) >= m_settled)
		{
			waiting.push_back(l);
			continue;
		}
		if (!m_out.graph.hasNode(l.match_frame) || !m_out.graph.hasNode(l.query_frame))
		{
			m_out.loops_without_nodes++;
			continue;
		}
		m_out.graph.addLoopEdge(l.match_frame, l.query_frame, l.T_match_query, l.information);
		m_out.loop_edges++;
		added++;
	}
	m_pending_loops = std::move(waiting);
	return added;
}

PoseGraphOptimisation DrivePoseGraphBuilder::optimise()
{
	m_optimised = true;
	// Online, mostly only the new loops' neighbourhoods move: the cost of
	// such an optimisation stays that of a few loops however long the
	// drive. Those leave the rest of the graph as it was, so now and then,
	// at sizes growing geometrically, every node and loop is solved
	// together: the total cost of those stays a few times the last one's.
	const size_t nodes = m_out.graph.nodes();
	const double growth = m_out.graph.options().online_whole_graph_growth;
	const bool whole = double(nodes) >= growth * double(m_nodes_at_whole_optimisation);
	if (whole) m_nodes_at_whole_optimisation = nodes;
	return m_out.graph.optimise(whole ? OptimisationScope::WholeGraph : OptimisationScope::NewLoops);
}

DrivePoseGraph buildDrivePoseGraph(
	const std::vector<double>& times, const Trajectory& odometry,
	const std::vector<std::optional<mrpt::math::TPose3D>>& registrations, const std::vector<FusedLoop>& loops,
	const PoseGraphOptions& options)
{
	DrivePoseGraphBuilder builder(options);
	for (double t : times) builder.addFrame(t);
	for (size_t i = 0; i < registrations.size(); i++) builder.setRegistration(i, registrations[i]);
	for (const auto& l : loops) builder.addLoop(l);
	builder.update(odometry, true);
	return builder.release();
}

}  // namespace placerec
