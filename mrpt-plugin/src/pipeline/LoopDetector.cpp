/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/verify/ScanRefinement.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <cstdio>
#include <stdexcept>

namespace placerec
{
namespace
{
/** Places whose prepared scans are kept: a revisit's frames refine against
 * the places of a few tens of metres of road, and both streams of a frame
 * against the same ones. */
constexpr size_t kPreparedScans = 32;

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
	f.scan = s.loop->scan;
	return f;
}

/** How far apart two loops of one query put their match frames: the
 * query seen from each, T_a_query * T_b_query^-1 is match b in match a. */
double matchSeparation(const mrpt::math::TPose3D& a, const mrpt::math::TPose3D& b)
{
	return (mrpt::poses::CPose3D(a) + (-mrpt::poses::CPose3D(b))).norm();
}

/** The scans contradict a video loop (the fusion leaves it out). */
bool scansContradict(const StreamLoop& l)
{
	return l.scan == ScanCheck::NoOverlap || l.scan == ScanCheck::Disagrees;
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
	if (options.fused_scan_check)
		accepted.erase(std::remove_if(accepted.begin(), accepted.end(), [](const StreamFrameResult* s) {
						   return s->stream == "video" && scansContradict(*s->loop);
					   }),
					   accepted.end());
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
	if (matchSeparation(a.verification.T_match_query, b.verification.T_match_query) > options.and_max_distance_m)
		return std::nullopt;
	// One estimate: the scan-refined one (both streams' refinements register
	// the same scans), else the more probable stream's, with its match frame.
	const StreamFrameResult* chosen = a.probability >= b.probability ? accepted[0] : accepted[1];
	if (a.scanRefined() != b.scanRefined()) chosen = a.scanRefined() ? accepted[0] : accepted[1];
	FusedLoop f = fromStream(*chosen);
	f.streams = accepted[0]->stream + "+" + accepted[1]->stream;
	f.probability = std::min(a.probability, b.probability);
	f.inliers = a.verification.inliers + b.verification.inliers;
	return f;
}

namespace
{
/** The places up to `each_side` either side of the first hypothesis's, in
 * the order the places were added, that are not hypotheses already and
 * could be candidates (FabMapQuery::eligible_places), nearest first; each
 * with its posterior where FAB-MAP reported it among its candidates, else
 * 0. */
std::vector<PlaceProbability> neighbourHypotheses(
	const std::vector<PlaceProbability>& hypotheses, const FabMapQuery& query, int each_side)
{
	std::vector<PlaceProbability> out;
	if (hypotheses.empty() || each_side <= 0) return out;
	const int64_t best = hypotheses.front().place;
	auto taken = [&](int64_t place) {
		return std::any_of(hypotheses.begin(), hypotheses.end(), [&](const auto& h) { return h.place == place; });
	};
	for (int d = 1; d <= each_side; d++)
		for (const int64_t place : {best - d, best + d})
		{
			if (place < 0 || place >= int64_t(query.eligible_places) || taken(place)) continue;
			PlaceProbability n;
			n.place = uint32_t(place);
			for (const auto& c : query.candidates)
				if (c.place == n.place) n = c;
			out.push_back(n);
		}
	return out;
}
}  // namespace

struct LoopDetector::StreamState
{
	StreamModel model;
	/** Reporting at least the stream's hypotheses a query. */
	FabMap fabmap;
	/** Which of FAB-MAP's candidates the stream verifies. */
	LoopHypothesisRule hypotheses;
	/** Places each side of the best candidate verified when none of them
	 * verifies (LoopDetectionOptions::neighbourHypotheses). */
	int neighbour_hypotheses = 0;
	/** The frame that created each place, and its located features. */
	std::vector<size_t> place_frame;
	std::vector<std::shared_ptr<const LocatedFeatures>> place_features;
	/** The drive has shown this stream's sensor. */
	bool seen_sensor = false;

	/** The verification options with the stream's own inlier count. */
	GeometricVerifier verifier;
	/** The stream's features come from the scans (lidar): registering the
	 * scans is part of its own decision. */
	bool decides_with_scans = false;

	StreamState(
		StreamModel m, const FabMapOptions& o, const VerificationOptions& v, const LoopDetectionOptions& loops)
		: model(std::move(m)),
		  fabmap(model.fabmap, loops.reportingHypotheses(o, model.stream()), FabMapVariant::InvertedIndex2),
		  hypotheses(loops.hypothesisRule(o.loop_probability_threshold, model.stream())),
		  neighbour_hypotheses(loops.neighbourHypotheses(model.stream())),
		  verifier(v.forStream(model.stream())),
		  decides_with_scans(model.stream() == "lidar")
	{
	}
};

LoopDetector::LoopDetector(
	std::vector<StreamModel> streams, const FabMapOptions& fabmap, const VerificationOptions& verification,
	const LoopDetectionOptions& options)
	: m_prepared_scans(std::make_unique<PreparedScanCache>(kPreparedScans, refinementParams(verification))),
	  m_verification(verification),
	  m_options(options)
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
		m_streams.push_back(std::make_unique<StreamState>(std::move(m), fabmap, verification, m_options));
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

	const auto hypotheses = s.hypotheses.hypotheses(r.step.query);
	if (hypotheses.empty()) return r;
	t0 = std::chrono::steady_clock::now();
	StreamLoop loop;
	loop.query_frame = frame.index;
	loop.probability = LoopHypothesisRule::mass(hypotheses);
	bool verified = false;
	auto verifyPlace = [&](uint32_t place, double probability) {
		LoopHypothesis v;
		v.match_frame = s.place_frame.at(place);
		v.probability = probability;
		v.verification = s.verifier.verify(*r.located, *s.place_features.at(place));
		verified = verified || v.verification.accepted;
		loop.hypotheses.push_back(std::move(v));
	};
	for (const auto& h : hypotheses) verifyPlace(h.place, h.probability);
	loop.fabmap_hypotheses = loop.hypotheses.size();
	if (!verified)
		for (const PlaceProbability& n : neighbourHypotheses(hypotheses, r.step.query, s.neighbour_hypotheses))
			verifyPlace(n.place, n.probability);
	// Until the scans have had their say (process()): the first.
	const auto& first = loop.hypotheses.front();
	loop.match_frame = first.match_frame;
	loop.verification = first.verification;
	r.loop = std::move(loop);
	r.verification_ms = msSince(t0);
	return r;
}

void LoopDetector::chooseHypothesis(StreamLoop& loop, bool decides_with_scans, const Cloud* query) const
{
	std::vector<size_t> order;
	for (size_t k = 0; k < loop.hypotheses.size(); k++)
		if (loop.hypotheses[k].verification.accepted) order.push_back(k);
	std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
		return loop.hypotheses[a].verification.inliers > loop.hypotheses[b].verification.inliers;
	});
	auto take = [&](size_t k, const VerificationResult& v) {
		loop.rank = k + 1;
		loop.match_frame = loop.hypotheses[k].match_frame;
		loop.verification = v;
	};
	const size_t best = order.empty() ? 0 : order.front();
	take(best, loop.hypotheses[best].verification);
	loop.scan = ScanCheck::NotRun;
	if (order.empty() || !query || !m_verification.scan_refinement) return;
	// The accepted hypotheses by inliers: a stream that decides with its
	// scans takes the first they refine; the others take their best and
	// let the scans refine it where they can.
	std::optional<std::pair<size_t, VerificationResult>> first_failure;
	for (size_t k : order)
	{
		const auto it = m_place_clouds.find(loop.hypotheses[k].match_frame);
		if (it == m_place_clouds.end())
		{
			if (!decides_with_scans) return;
			continue;
		}
		VerificationResult v = loop.hypotheses[k].verification;
		const auto prepared = m_prepared_scans->get(it->first, it->second);
		const ScanRefinementResult r =
			refineWithScanRegistration(v, query->points, *it->second, *prepared, m_verification);
		if (r.check == ScanCheck::Refined || !decides_with_scans)
		{
			if (r.check == ScanCheck::Refined)
				take(k, v);
			else
				loop.verification.reason += "; scans not used: " + v.reason;
			loop.scan = r.check;
			loop.scan_overlap = r.overlap;
			return;
		}
		if (!first_failure)
		{
			first_failure.emplace(k, v);
			loop.scan = r.check;
			loop.scan_overlap = r.overlap;
		}
	}
	if (first_failure) take(first_failure->first, first_failure->second);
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
	// The scan each stream's accepted hypotheses are registered against,
	// and each stream's frame through to its chosen hypothesis: in parallel
	// where asked (each stream owns its state; the frame, the cloud and the
	// place clouds are read-only until all are done).
	const auto& vo = m_verification;
	auto buildCloud = [&]() -> std::shared_ptr<const Cloud> {
		if (!vo.scan_refinement || !frame.lidar) return nullptr;
		return std::make_shared<const Cloud>(registrationScan(*frame.lidar, vo.scan_voxel_m, vo.scan_local_map));
	};
	const bool parallel = m_options.parallel_streams && m_streams.size() > 1;
	const std::shared_future<std::shared_ptr<const Cloud>> cloud_future =
		std::async(parallel ? std::launch::async : std::launch::deferred, buildCloud).share();
	auto runStream = [this, &frame, &cloud_future](size_t k) {
		StreamFrameResult r = processStream(*m_streams[k], frame);
		if (r.loop)
		{
			const auto t0 = std::chrono::steady_clock::now();
			chooseHypothesis(*r.loop, m_streams[k]->decides_with_scans, cloud_future.get().get());
			r.scan_ms = msSince(t0);
		}
		return r;
	};
	if (parallel)
	{
		std::vector<std::future<StreamFrameResult>> others;
		for (size_t k = 1; k < m_streams.size(); k++) others.push_back(std::async(std::launch::async, runStream, k));
		out.streams[0] = runStream(0);
		for (size_t k = 1; k < m_streams.size(); k++) out.streams[k] = others[k - 1].get();
	}
	else
		for (size_t k = 0; k < m_streams.size(); k++) out.streams[k] = runStream(k);
	const std::shared_ptr<const Cloud> cloud = cloud_future.get();
	if (cloud)
		for (const auto& s : out.streams)
			if (s.has_sensor && s.step.update == PlaceUpdate::AddedNewPlace) m_place_clouds[frame.index] = cloud;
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
