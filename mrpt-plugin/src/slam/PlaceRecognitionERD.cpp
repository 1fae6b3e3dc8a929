/* Multi-sensor place recognition (placerec). */
#include <mrpt/config/CConfigFile.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/core/FrameGrouper.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/core/SweepDeskew.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/StereoAdaptor.h>
#include <placerec/pipeline/ModelFiles.h>
#include <placerec/slam/DriveLoopCloser.h>
#include <placerec/slam/PlaceRecognitionERD.h>
#include <placerec/slam/PoseGraphOptions.h>

#include <iostream>

namespace placerec
{
using mrpt::poses::CPose3D;

struct PlaceRecognitionERD::Parts
{
	std::string model_path, config_path;
	DriveReaderOptions reading;
	/** The odometry noise that anchors a frame to its node. */
	PoseGraphOptions graph;
	std::unique_ptr<DriveLoopCloser> closer;
	Trajectory odometry;
	/** The time each node was registered (its pose is the odometry then). */
	std::map<mrpt::graphs::TNodeID, double> node_time;
	/** Per frame: its node and T_node_frame. */
	std::vector<std::pair<mrpt::graphs::TNodeID, CPose3D>> frame_anchor;
	/** The reader's frame-grouping rule (DriveReader's): a scan and a
	 * stereo pair that are each other's nearest within
	 * max_time_difference_s make a frame, any other observation one alone,
	 * settled once the log has moved 2 x max_time_difference_s past it. */
	std::optional<FrameGrouper> grouper;
	/** Observations waiting for their frame to settle, by grouper id. */
	std::map<size_t, mrpt::obs::CObservation::Ptr> waiting;
	size_t next_id = 0;
	double first_t = -1;
};

PlaceRecognitionERD::PlaceRecognitionERD() : m(std::make_unique<Parts>())
{
	m->model_path = defaultModelPath();
	m->config_path = defaultConfigPath();
}

PlaceRecognitionERD::~PlaceRecognitionERD() = default;

void PlaceRecognitionERD::loadParams(const std::string& config_file)
{
	const mrpt::config::CConfigFile ini(config_file);
	// Empty values keep the installed model and configuration.
	if (const auto v = ini.read_string("PlaceRecognitionERD", "model", "", false); !v.empty()) m->model_path = v;
	if (const auto v = ini.read_string("PlaceRecognitionERD", "placerec_config", "", false); !v.empty())
		m->config_path = v;
	LoopDetectorSettings settings;
	const auto config = openAppConfig(m->config_path);
	settings.load(*config);
	m->graph.load(*config);
	m->reading = settings.reading;
	m->closer = std::make_unique<DriveLoopCloser>(settings.makeDetector(m->model_path), settings.verification, m->graph);
	m->grouper.emplace(m->reading.grouping.max_time_difference_s);
}

void PlaceRecognitionERD::printParams() const
{
	std::cout << "[PlaceRecognitionERD] model " << m->model_path << ", configuration " << m->config_path << "\n";
}

void PlaceRecognitionERD::getEdgesStats(std::map<std::string, int>* edge_types_to_num) const
{
	// MRPT's engine counts edges under the types it registered; these loop
	// edges are 3-D registrations (features, then ICP of the scans).
	if (edge_types_to_num) (*edge_types_to_num)["ICP3D"] = int(m_loops);
}

const DriveLoopCloser* PlaceRecognitionERD::loopCloser() const { return m->closer.get(); }

std::optional<double> PlaceRecognitionERD::nodeTime(mrpt::graphs::TNodeID node) const
{
	const auto it = m->node_time.find(node);
	if (it == m->node_time.end()) return std::nullopt;
	return it->second;
}

bool PlaceRecognitionERD::updateState(
	mrpt::obs::CActionCollection::Ptr, mrpt::obs::CSensoryFrame::Ptr, mrpt::obs::CObservation::Ptr observation)
{
	this->m_just_inserted_lc = false;
	if (!observation || !m->closer) return false;
	const double t = mrpt::Clock::toDouble(observation->timestamp);
	if (m->first_t < 0) m->first_t = t;
	// Nodes the node decider has just added were placed at this time; the
	// root is the drive's start.
	for (const auto& [id, pose] : this->m_graph->nodes)
		if (!m->node_time.count(id)) m->node_time[id] = id == this->m_graph->root ? m->first_t : t;
	std::vector<FrameSlots> settled;
	if (const auto* o = dynamic_cast<const mrpt::obs::CObservationOdometry*>(observation.get()))
	{
		if (m->odometry.empty() || t > m->odometry.poses().back().timestamp_s)
			m->odometry.append(t, CPose3D(o->odometry).asTPose());
		settled = m->grouper->advanceTo(t);
	}
	else if (const bool lidar = isLidarObservation(*observation);
			 lidar || dynamic_cast<const mrpt::obs::CObservationStereoImages*>(observation.get()))
	{
		// A rotating scan stands for its sweep's middle (lidarObservationTime);
		// one whose sweep duration makes no sense is not used.
		double at = t;
		try
		{
			if (lidar) at = lidarObservationTime(*observation);
		}
		catch (const std::exception& e)
		{
			MRPT_LOG_WARN_STREAM("placerec: lidar observation '" << observation->sensorLabel << "' not used: " << e.what());
			return false;
		}
		m->waiting[m->next_id] = observation;
		settled = m->grouper->push(lidar ? SensorKind::Lidar : SensorKind::Camera, at, m->next_id++);
	}
	for (const FrameSlots& f : settled) processFrame(f);
	return this->m_just_inserted_lc;
}

void PlaceRecognitionERD::processFrame(const FrameSlots& slots)
{
	auto take = [&](const std::optional<size_t>& id) {
		mrpt::obs::CObservation::Ptr o;
		if (!id) return o;
		o = m->waiting.at(*id);
		m->waiting.erase(*id);
		return o;
	};
	const mrpt::obs::CObservation::Ptr lidar = take(slots.lidar), stereo = take(slots.camera);
	const double t = slots.timestamp_s;
	SensorFrame frame;
	frame.index = m_frames;
	frame.timestamp_s = t;
	if (lidar) frame.lidar = lidarCloudFromObservation(*lidar, m->reading.lidar);
	// The odometry read so far reaches about the frame's time; the sweep's
	// last columns are compensated by its motion carried on (deskewSweep).
	if (frame.lidar && m->reading.lidar.deskew) deskewSweep(*frame.lidar, m->odometry);
	if (stereo)
		frame.stereo = stereoPairFromObservation(
			dynamic_cast<const mrpt::obs::CObservationStereoImages&>(*stereo), m->reading.stereo, "graph-slam");
	auto odometryAt = [&](double when) { return m->odometry.poseNear(when, kOdometryMaxGapS); };
	// The frame's anchor: the latest node registered at or before it.
	const auto odo_frame = odometryAt(t);
	mrpt::graphs::TNodeID node = 0;
	double node_t = -1;
	for (const auto& [id, nt] : m->node_time)
		if (nt <= t + 1e-9 && nt >= node_t) node = id, node_t = nt;
	const auto odo_node = node_t >= 0 ? odometryAt(node_t) : std::nullopt;
	if (!odo_frame || !odo_node) return;  // no odometry yet: the frame cannot be placed
	m->frame_anchor.emplace_back(node, CPose3D(*odo_frame) - CPose3D(*odo_node));
	const ClosedFrame closed = m->closer->process(frame, m->odometry);
	m_frames++;
	if (!closed.detection || !closed.detection->fused) return;
	const FusedLoop& loop = *closed.detection->fused;
	const auto& [node_m, T_nm_m] = m->frame_anchor.at(loop.match_frame);
	const auto& [node_q, T_nq_q] = m->frame_anchor.at(loop.query_frame);
	if (node_m == node_q)
	{
		m_loops_on_one_node++;
		return;
	}
	// The loop joins two frames; the edge joins their nodes, through the
	// odometry from each node to its frame and that odometry's drift.
	const PoseGraphOptions& o = m->graph;
	auto anchorCovariance = [&](const CPose3D& T_node_frame) -> Matrix6 {
		if (T_node_frame.norm() < 1e-9 && T_node_frame.getRotationMatrix().asEigen().isIdentity(1e-12))
			return Matrix6::Zero();  // the frame is its node's
		return odometryCovariance(
			T_node_frame.norm(), o.odometry_sigma_m, o.odometry_sigma_per_m, o.odometry_sigma_deg,
			o.odometry_sigma_deg_per_m);
	};
	const InformedEdge edge = reanchoredLoop(
		loop.T_match_query, loop.information, T_nm_m.asTPose(), anchorCovariance(T_nm_m), T_nq_q.asTPose(),
		anchorCovariance(T_nq_q));
	const mrpt::poses::CPose3DPDFGaussianInf constraint(CPose3D(edge.T_from_to), edge.information);
	this->m_graph->insertEdge(node_m, node_q, constraint);
	this->registerNewEdge(node_m, node_q, constraint);
	this->m_just_inserted_lc = true;
	m_loops++;
}

}  // namespace placerec
