/* Multi-sensor place recognition (placerec). */
#include <placerec/io/DriveReader.h>
#include <placerec/slam/DriveLoopCloser.h>

namespace placerec
{
DriveLoopCloser::DriveLoopCloser(
	std::unique_ptr<LoopDetector> detector, const VerificationOptions& registration, PoseGraphOptions graph)
	: m_detector(std::move(detector)), m_registration(registration), m_graph_options(graph), m_online(graph)
{
	if (m_detector)
	{
		const auto names = m_detector->streams();
		for (size_t k = 0; k < names.size(); k++)
			if (names[k] == "lidar") m_lidar_stream = k;
	}
}

DriveLoopCloser::~DriveLoopCloser() = default;

ClosedFrame DriveLoopCloser::process(const SensorFrame& frame, const Trajectory& odometry)
{
	ClosedFrame out;
	m_times.push_back(frame.timestamp_s);
	m_online.addFrame(frame.timestamp_s);
	if (m_detector)
	{
		// The odometry pose at the frame, for the detector's odometry gate.
		out.detection = m_detector->process(frame, odometry.poseNear(frame.timestamp_s, kOdometryMaxGapS));
		const FrameResult& r = *out.detection;
		if (r.fused)
		{
			m_loops.push_back(*r.fused);
			m_online.addLoop(*r.fused);
		}
		// Without odometry, consecutive scans registered by the verifier
		// chain the graph (only while none has been seen).
		if (m_lidar_stream && odometry.empty())
		{
			const auto& current = r.streams[*m_lidar_stream].located;
			std::optional<mrpt::math::TPose3D> T;
			if (current && m_previous_lidar)
				if (const VerificationResult v = m_registration.verify(*current, *m_previous_lidar); v.accepted)
					T = v.T_match_query;
			m_registrations.resize(frame.index + 1);
			m_registrations[frame.index] = T;
			m_online.setRegistration(frame.index, T);
			m_previous_lidar = current;
		}
	}
	out.loop_edges_added = m_online.update(odometry, false);
	m_edges_since_optimised += out.loop_edges_added;
	const size_t every = size_t(m_graph_options.optimise_every_loops);
	if (every > 0 && m_edges_since_optimised >= every)
	{
		out.optimised = m_online.optimise();
		m_edges_since_optimised = 0;
		m_online_optimisations++;
	}
	return out;
}

Trajectory DriveLoopCloser::trajectory() const { return m_online.graph().graph.trajectory(); }
const DrivePoseGraph& DriveLoopCloser::onlineGraph() const { return m_online.graph(); }

DrivePoseGraph DriveLoopCloser::finish(const Trajectory& odometry) const
{
	return buildDrivePoseGraph(m_times, odometry, m_registrations, m_loops, m_graph_options);
}

}  // namespace placerec
