/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/verify/ScanRefinement.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <future>
#include <cstdio>
#include <stdexcept>

namespace placerec
{
namespace
{
double msSince(std::chrono::steady_clock::time_point t0)
{
	return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

FusedLoop fromStream(const StreamFrameResult& s)
{
	FusedLoop f;
	f.query_frame = s.loop->query_frame;
	f.match_frame = s.loop->match_frame;
	f.probability = s.loop->probability;
	f.streams = s.stream;
	f.T_match_query = s.loop->verification.T_match_query;
	f.information = s.loop->verification.information;
	f.inliers = s.loop->verification.inliers;
	return f;
}

/** Halfway between two poses: mean translation, rotation by slerp. */
mrpt::math::TPose3D midpoint(const mrpt::math::TPose3D& a, const mrpt::math::TPose3D& b)
{
	const mrpt::poses::CPose3D pa(a), pb(b);
	const Eigen::Quaterniond qa(pa.getRotationMatrix().asEigen()), qb(pb.getRotationMatrix().asEigen());
	const Eigen::Matrix3d r = qa.slerp(0.5, qb).toRotationMatrix();
	mrpt::math::CMatrixDouble33 rot;
	rot = r;
	const mrpt::math::CVectorFixedDouble<3> t(
		std::array<double, 3>{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2}.data());
	return mrpt::poses::CPose3D::FromRotationAndTranslation(rot, t).asTPose();
}
}  // namespace

std::optional<FusedLoop> fuseStreamLoops(
	const std::vector<StreamFrameResult>& streams, const LoopDetectionOptions& options)
{
	std::vector<const StreamFrameResult*> accepted;
	for (const auto& s : streams)
		if (s.loop && s.loop->verification.accepted) accepted.push_back(&s);
	if (options.fusion == "video" || options.fusion == "lidar")
	{
		for (const auto* s : accepted)
			if (s->stream == options.fusion) return fromStream(*s);
		return std::nullopt;
	}
	if (options.fusion == "or")
	{
		const StreamFrameResult* best = nullptr;
		for (const auto* s : accepted)
			if (!best || s->loop->probability > best->loop->probability) best = s;
		if (!best) return std::nullopt;
		return fromStream(*best);
	}
	// and
	if (accepted.size() < 2) return std::nullopt;
	const auto& a = *accepted[0]->loop;
	const auto& b = *accepted[1]->loop;
	const size_t gap = a.match_frame > b.match_frame ? a.match_frame - b.match_frame : b.match_frame - a.match_frame;
	if (gap > size_t(options.and_frame_tolerance)) return std::nullopt;
	FusedLoop f = fromStream(a.probability >= b.probability ? *accepted[0] : *accepted[1]);
	f.streams = accepted[0]->stream + "+" + accepted[1]->stream;
	f.probability = std::min(a.probability, b.probability);
	// The two transforms are estimates of one relative pose; when the match
	// frames differ, the average refers to the more probable stream's frame
	// (consecutive frames of one place are a few metres apart at most, inside
	// the tolerance this fusion is for).
	f.T_match_query = midpoint(a.verification.T_match_query, b.verification.T_match_query);
	f.information = a.verification.information + b.verification.information;
	f.inliers = a.verification.inliers + b.verification.inliers;
	return f;
}

struct LoopDetector::StreamState
{
	StreamModel model;
	FabMap fabmap;
	/** The frame that created each place, and its located features. */
	std::vector<size_t> place_frame;
	std::vector<std::shared_ptr<const LocatedFeatures>> place_features;
	/** The drive has shown this stream's sensor. */
	bool seen_sensor = false;

	/** The verification options with the stream's own inlier count. */
	GeometricVerifier verifier;

	StreamState(StreamModel m, const FabMapOptions& o, const VerificationOptions& v)
		: model(std::move(m)),
		  fabmap(model.fabmap, o, FabMapVariant::InvertedIndex2),
		  verifier(v.forStream(model.stream()))
	{
	}
};

LoopDetector::LoopDetector(
	std::vector<StreamModel> streams, const FabMapOptions& fabmap, const VerificationOptions& verification,
	const LoopDetectionOptions& options)
	: m_verification(verification), m_options(options)
{
	for (auto& m : streams)
	{
		if (!m.words || !m.fabmap) throw std::invalid_argument("a stream model lacks its vocabulary or FAB-MAP model");
		const auto& voc = m.words->vocabulary();
		if (m.fabmap->vocabularySize() != voc.size() ||
			(!m.fabmap->vocabulary_id.empty() && m.fabmap->vocabulary_id != voc.id()))
			throw std::invalid_argument(
				"the " + m.stream() + " FAB-MAP model is for vocabulary '" + m.fabmap->vocabulary_id + "' (" +
				std::to_string(m.fabmap->vocabularySize()) + " words), the vocabulary is '" + voc.id() + "' (" +
				std::to_string(voc.size()) + " words)");
		for (const auto& s : m_streams)
			if (s->model.stream() == m.stream()) throw std::invalid_argument("stream '" + m.stream() + "' given twice");
		m_streams.push_back(std::make_unique<StreamState>(std::move(m), fabmap, verification));
	}
}

LoopDetector::~LoopDetector() = default;

std::vector<std::string> LoopDetector::streams() const
{
	std::vector<std::string> out;
	for (const auto& s : m_streams) out.push_back(s->model.stream());
	return out;
}

size_t LoopDetector::places(size_t stream) const { return m_streams.at(stream)->fabmap.places(); }

StreamFrameResult LoopDetector::processStream(StreamState& s, const SensorFrame& frame) const
{
	StreamFrameResult r;
	r.stream = s.model.stream();
	auto t0 = std::chrono::steady_clock::now();
	auto features = s.model.words->features().extract(frame);
	if (!features) return r;
	r.has_sensor = true;
	r.features = size_t(features->descriptors.rows());
	const WordIds words = s.model.words->words(features->descriptors);
	r.located = std::make_shared<const LocatedFeatures>(std::move(features->located));
	r.features_ms = msSince(t0);

	t0 = std::chrono::steady_clock::now();
	r.step = s.fabmap.process(words);
	if (r.step.update == PlaceUpdate::AddedNewPlace)
	{
		s.place_frame.push_back(frame.index);
		s.place_features.push_back(r.located);
	}
	for (const auto& c : r.step.query.candidates) r.candidate_frames.push_back(s.place_frame.at(c.place));
	r.fabmap_ms = msSince(t0);

	const auto tentative = r.step.query.tentativeLoop(s.fabmap.options().loop_probability_threshold);
	if (!tentative) return r;
	t0 = std::chrono::steady_clock::now();
	StreamLoop loop;
	loop.query_frame = frame.index;
	loop.match_frame = s.place_frame.at(tentative->place);
	loop.probability = tentative->probability;
	loop.verification = s.verifier.verify(*r.located, *s.place_features.at(tentative->place));
	r.loop = std::move(loop);
	r.verification_ms = msSince(t0);
	return r;
}


void LoopDetector::refineWithScans(StreamLoop& loop, const Cloud& query) const
{
	const auto it = m_place_clouds.find(loop.match_frame);
	if (it == m_place_clouds.end()) return;
	loop.scan_overlap = refineWithScanRegistration(loop.verification, query, *it->second, m_verification);
	loop.scan_refined = loop.verification.accepted;
}

void LoopDetector::checkAgainstOdometry(StreamLoop& loop) const
{
	if (m_options.odometry_gate_m <= 0 && m_options.odometry_gate_per_m <= 0) return;
	if (loop.query_frame >= m_motion.size() || loop.match_frame >= m_motion.size()) return;
	const auto& q = m_motion[loop.query_frame];
	const auto& m = m_motion[loop.match_frame];
	if (!q.known || !m.known) return;
	const mrpt::poses::CPose3D predicted = mrpt::poses::CPose3D(q.pose) - mrpt::poses::CPose3D(m.pose);
	const auto& T = loop.verification.T_match_query;
	const double off = std::sqrt(
		(predicted.x() - T.x) * (predicted.x() - T.x) + (predicted.y() - T.y) * (predicted.y() - T.y) +
		(predicted.z() - T.z) * (predicted.z() - T.z));
	const double allowed =
		m_options.odometry_gate_m + m_options.odometry_gate_per_m * std::abs(q.distance_m - m.distance_m);
	const mrpt::poses::CPose3D turn = mrpt::poses::CPose3D(T) - predicted;
	const double turned_deg = Eigen::AngleAxisd(turn.getRotationMatrix().asEigen()).angle() * 180 / M_PI;
	char why[160];
	if (off > allowed)
		std::snprintf(why, sizeof why, "odometry disagrees (%.1f m off, %.1f m allowed)", off, allowed);
	else if (turned_deg > m_options.odometry_gate_deg)
		std::snprintf(why, sizeof why, "odometry disagrees (turned %.0f deg from it, %.0f allowed)", turned_deg,
					  m_options.odometry_gate_deg);
	else
		return;
	loop.verification.accepted = false;
	loop.verification.reason = why;
}

FrameResult LoopDetector::process(const SensorFrame& frame, const std::optional<mrpt::math::TPose3D>& odometry)
{
	FrameMotion motion;
	if (odometry)
	{
		motion.known = true;
		motion.pose = *odometry;
		// Distance driven: along the odometry, from the last frame that had it.
		for (auto it = m_motion.rbegin(); it != m_motion.rend(); ++it)
			if (it->known)
			{
				motion.distance_m = it->distance_m + mrpt::poses::CPose3D(*odometry).distanceTo(mrpt::poses::CPose3D(it->pose));
				break;
			}
	}
	m_motion.resize(std::max(m_motion.size(), frame.index + 1));
	m_motion[frame.index] = motion;

	FrameResult out;
	out.frame = frame.index;
	out.timestamp_s = frame.timestamp_s;
	out.streams.resize(m_streams.size());
	if (m_options.parallel_streams && m_streams.size() > 1)
	{
		// Each stream owns its state; only the read-only frame is shared.
		std::vector<std::future<StreamFrameResult>> others;
		for (size_t k = 1; k < m_streams.size(); k++)
			others.push_back(std::async(std::launch::async, [this, k, &frame] {
				return processStream(*m_streams[k], frame);
			}));
		out.streams[0] = processStream(*m_streams[0], frame);
		for (size_t k = 1; k < m_streams.size(); k++) out.streams[k] = others[k - 1].get();
	}
	else
		for (size_t k = 0; k < m_streams.size(); k++) out.streams[k] = processStream(*m_streams[k], frame);

	const auto& vo = m_verification;
	std::shared_ptr<const Cloud> cloud;
	if (vo.scan_refinement && frame.lidar)
	{
		cloud = std::make_shared<const Cloud>(registrationCloud(*frame.lidar, vo.scan_voxel_m));
		for (auto& s : out.streams)
			if (s.loop && s.loop->verification.accepted) refineWithScans(*s.loop, *cloud);
		for (const auto& s : out.streams)
			if (s.has_sensor && s.step.update == PlaceUpdate::AddedNewPlace) m_place_clouds[frame.index] = cloud;
	}
	for (auto& s : out.streams)
		if (s.loop && s.loop->verification.accepted) checkAgainstOdometry(*s.loop);

	// Fusion among the streams the drive has shown so far: a rawlog with
	// one sensor runs that stream alone (a stream that never had its sensor
	// has no loop to offer).
	std::vector<size_t> active;
	for (size_t k = 0; k < out.streams.size(); k++)
	{
		if (out.streams[k].has_sensor) m_streams[k]->seen_sensor = true;
		if (m_streams[k]->seen_sensor) active.push_back(k);
	}
	LoopDetectionOptions fusion = m_options;
	if (active.size() == 1) fusion.fusion = out.streams[active[0]].stream;
	out.fused = fuseStreamLoops(out.streams, fusion);
	return out;
}

}  // namespace placerec
