/* Multi-sensor place recognition (placerec). */
#include "MatchApp.h"

#include "InlierDrawing.h"
#include "InlierTruth.h"
#include "KeypointRepeatability.h"
#include "TrajectoryPlot.h"

#include <mrpt/poses/CPose3D.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/core/RigidTransform.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/verify/ScanRefinement.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/TrajectoryError.h>

#include <opencv2/core/mat.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>

namespace placerec
{
namespace
{
const char* kUsage =
	"usage: placerec-match (--clouds QUERY MATCH | --rawlog DRIVE.rawlog --frames Q,M [--truth GT.txt]\n"
	"                       [--draw FILE.png]) [--config FILE.ini]\n"
	"  verifies one pair of frames geometrically and says why they match or not\n"
	"  --clouds   two point-cloud files (KITTI .bin, .pcd, .ply): the lidar stream\n"
	"  --rawlog   a drive, with --frames the two frame indices (as placerec-detect numbers them)\n"
	"  --truth    the drive's ground truth (TUM): the true T_match_query, each stream's error from\n"
	"             it, and which video inliers are the same scene point\n"
	"  --draw     the two left images with the video inliers (PNG; coloured by --truth)\n"
	"  --config   INI configuration (default: share/placerec/config-ini/placerec.ini)\n";

size_t parseIndex(const std::string& s)
{
	const auto v = parseCount(s);
	if (!v) throw UsageError("--frames: '" + s + "' is not a frame index");
	return size_t(*v);
}
}  // namespace

bool MatchApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	*this = MatchApp();
	const CommandLine cl(args, {"rawlog", "frames", "config", "truth", "draw"}, {"help", "clouds"});
	if (cl.has("help"))
	{
		out << kUsage;
		return false;
	}
	if (cl.has("clouds"))
	{
		m_clouds = cl.positional();
		if (m_clouds.size() != 2) throw UsageError("--clouds takes two point-cloud files");
		if (cl.has("rawlog")) throw UsageError("give --clouds or --rawlog, not both");
		if (cl.has("truth") || cl.has("draw")) throw UsageError("--truth and --draw need --rawlog");
	}
	else
	{
		if (!cl.positional().empty()) throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
		m_rawlog = cl.required("rawlog");
		const auto frames = splitList(cl.required("frames"));
		if (frames.size() != 2) throw UsageError("--frames takes two indices, QUERY,MATCH");
		m_query = parseIndex(frames[0]);
		m_match = parseIndex(frames[1]);
		m_truth = cl.get("truth", "");
		m_draw = cl.get("draw", "");
		// Read before the rawlog, so that a bad file fails at once.
		if (!m_truth.empty()) m_ground_truth = readTumTrajectory(m_truth);
	}
	m_config = cl.get("config", defaultConfigPath());
	const auto cfg = openAppConfig(m_config);
	m_reading.load(*cfg);
	m_vdlsd.load(*cfg);
	m_sift.load(*cfg);
	m_verification.load(*cfg);
	return true;
}

LocatedFeatures MatchApp::located(const std::string& stream, const SensorFrame& frame) const
{
	return makeStreamFeatures(stream, m_vdlsd, m_sift)->extract(frame).value().located;
}

void MatchApp::report(std::ostream& out, const StreamResult& s) const
{
	const auto& r = s.result;
	const auto& p = r.T_match_query;
	char line[256];
	out << s.stream << ": " << (r.accepted ? "ACCEPTED" : "rejected") << " (" << r.reason << ")\n";
	std::snprintf(line, sizeof line, "  features %zu / %zu, ratio-test matches %zu, inliers %zu, residual %.3f m\n",
				  s.query_features, s.match_features, r.matches, r.inliers, r.residual_m);
	out << line;
	if (r.inliers >= 3)
	{
		std::snprintf(line, sizeof line,
					  "  T_match_query: x %.3f y %.3f z %.3f m, roll %.2f pitch %.2f yaw %.2f deg\n", p.x, p.y, p.z,
					  p.roll * 180 / M_PI, p.pitch * 180 / M_PI, p.yaw * 180 / M_PI);
		out << line;
	}
}

int MatchApp::run(std::ostream& out)
{
	m_results.clear();
	// As placerec-detect does: the lidar stream's own inlier count, and an
	// accepted loop between two scans refined by registering them.
	auto verifyPair = [&](const std::string& stream, const SensorFrame& query, const SensorFrame& match)
	{
		LocatedFeatures q = located(stream, query), m = located(stream, match);
		VerificationResult r = GeometricVerifier(m_verification.forStream(stream)).verify(q, m);
		if (r.accepted && m_verification.scan_refinement && query.lidar && match.lidar)
			refineWithScanRegistration(
				r, registrationCloud(*query.lidar, m_verification.scan_voxel_m, m_verification.scan_local_map),
				registrationScan(*match.lidar, m_verification.scan_voxel_m, m_verification.scan_local_map), m_verification);
		m_results.push_back({stream, q.size(), m.size(), r});
		report(out, m_results.back());
		return std::pair{std::move(q), std::move(m)};
	};
	if (!m_clouds.empty())
	{
		SensorFrame q, m;
		q.lidar = readCloudFile(m_clouds[0]);
		m.lidar = readCloudFile(m_clouds[1]);
		for (const auto* c : {&q, &m})
			if (c->lidar->empty()) throw InputError(c == &q ? m_clouds[0] : m_clouds[1], "point cloud holds no points");
		out << "query " << m_clouds[0] << ", match " << m_clouds[1] << "\n";
		verifyPair("lidar", q, m);
		return 0;
	}

	std::optional<SensorFrame> query, match;
	DriveReader reader(m_rawlog, m_reading);
	const DriveSummary summary = reader.read([&](SensorFrame& f)
	{
		if (f.index == m_query) query = f;
		if (f.index == m_match) match = f;
	});
	for (const auto& [index, frame] : {std::pair{m_query, &query}, std::pair{m_match, &match}})
		if (!*frame)
			throw InputError(m_rawlog, "has no frame " + std::to_string(index) + " (it has " +
										   std::to_string(summary.frames) + " frames)");
	if (!m_draw.empty() && !(query->stereo && match->stereo))
		throw InputError(m_rawlog, "--draw: frames " + std::to_string(m_query) + " and " + std::to_string(m_match) +
									   " are not both stereo frames");
	const std::optional<mrpt::poses::CPose3D> truth = trueMatchQuery(query->timestamp_s, match->timestamp_s);
	out << "query frame " << m_query << " (t " << std::to_string(query->timestamp_s) << "), match frame " << m_match
		<< " (t " << std::to_string(match->timestamp_s) << ") of " << m_rawlog << "\n";
	if (truth)
		out << mrpt::format("true T_match_query (%s): x %.3f y %.3f z %.3f m, yaw %.2f deg\n", m_truth.c_str(),
							truth->x(), truth->y(), truth->z(), truth->yaw() * 180 / M_PI);
	auto against = [&](const VerificationResult& r)
	{
		if (!truth || r.inliers < 3) return;
		const LoopTruth t = loopAgainstGroundTruth(m_ground_truth, query->timestamp_s, match->timestamp_s, r.T_match_query);
		out << mrpt::format("  error from the truth: %.3f m, %.2f deg\n", t.translation_error_m, t.rotation_error_deg);
	};
	bool any = false;
	if (query->lidar && match->lidar)
	{
		const auto [q, m] = verifyPair("lidar", *query, *match);
		against(m_results.back().result);
		// Why a pair at a true place verifies or not: its keypoints, or its
		// descriptors (a video pair's inliers are classified below).
		if (truth)
		{
			const KeypointRepeatability k = keypointRepeatability(
				q, m, matchDescriptors(q, m, m_verification.ratio, m_verification.mutual),
				toIsometry(truth->asTPose()), m_verification.inlier_threshold_m);
			out << mrpt::format(
				"  keypoints against the truth: %zu of %zu repeated within %.2f m, %zu of them nearest in "
				"descriptor, %zu matched; %zu of %zu matches the same point\n",
				k.repeated, q.size(), m_verification.inlier_threshold_m, k.nearest_is_same, k.matched,
				k.matches_true, k.matches);
		}
		any = true;
	}
	if (query->stereo && match->stereo)
	{
		const auto [q, m] = verifyPair("video", *query, *match);
		const VerificationResult& r = m_results.back().result;
		against(r);
		std::vector<InlierTruth> classes;
		if (truth) classes = classifyAgainstTruth(q, m, r.inlier_pairs, toIsometry(truth->asTPose()));
		if (truth && !r.inlier_pairs.empty())
		{
			size_t n[3] = {0, 0, 0};
			for (InlierTruth c : classes) n[size_t(c)]++;
			out << mrpt::format(
				"  inliers against the truth: %zu the same point, %zu on its epipolar line only, %zu wrong (%.0f px)\n",
				n[0], n[1], n[2], kInlierTruthTolerancePx);
		}
		if (!m_draw.empty())
		{
			cv::Mat picture;
			drawInliers(query->stereo->left, match->stereo->left, q, m, r.inlier_pairs, classes,
						mrpt::format("video %zu -> %zu: %s, %zu inliers", m_query, m_match,
									 r.accepted ? "accepted" : "rejected", r.inliers),
						picture);
			writePng(m_draw, picture);
			out << "wrote " << m_draw << "\n";
		}
		any = true;
	}
	if (!any) throw InputError(m_rawlog, "frames " + std::to_string(m_query) + " and " + std::to_string(m_match) +
											 " share no sensor stream");
	return 0;
}

std::optional<mrpt::poses::CPose3D> MatchApp::trueMatchQuery(double query_s, double match_s) const
{
	if (m_truth.empty()) return std::nullopt;
	const auto q = m_ground_truth.interpolate(query_s), m = m_ground_truth.interpolate(match_s);
	if (!q || !m)
		throw InputError(m_truth, "has no pose at frame " + std::to_string(q ? m_match : m_query) + "'s time " +
									  std::to_string(q ? match_s : query_s) + " s");
	return mrpt::poses::CPose3D(*q) - mrpt::poses::CPose3D(*m);
}

}  // namespace placerec
