/* Multi-sensor place recognition (placerec). */
#include "LoopInspector.h"

#include <mrpt/poses/CPose3D.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/config/AppConfig.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/pipeline/ModelFiles.h>

#include <opencv2/imgproc.hpp>

#include "BgrImage.h"
#include "PlotColour.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace placerec
{
namespace
{
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrey(120, 120, 120), kRed = bgr(plot_colour::kRed),
				 kBlue = bgr(plot_colour::kBlue), kGreen = bgr(plot_colour::kGreen);

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, cv::Scalar colour = kBlack)
{
	cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

/** A grey or colour image as BGR, scaled into `box`; the scale used. */
double paste(const cv::Mat& src, cv::Mat& dst, const cv::Rect& box)
{
	const cv::Mat colour = asBgr(src);
	const double s = std::min(double(box.width) / colour.cols, double(box.height) / colour.rows);
	cv::Mat scaled;
	cv::resize(colour, scaled, cv::Size(std::max(1, int(colour.cols * s)), std::max(1, int(colour.rows * s))), 0, 0,
			   cv::INTER_AREA);
	scaled.copyTo(dst(cv::Rect(box.x, box.y, scaled.cols, scaled.rows)));
	return s;
}

/** The left-image pixel of a vehicle-frame point. */
std::optional<cv::Point2d> project(const StereoPair& pair, const Eigen::Vector3f& p)
{
	double x, y, z;
	mrpt::poses::CPose3D(pair.left_camera_pose_on_vehicle).inverseComposePoint(p.x(), p.y(), p.z(), x, y, z);
	if (z <= 0.1) return std::nullopt;
	return cv::Point2d(pair.fx * x / z + pair.cx, pair.fy * y / z + pair.cy);
}

/** A cloud's points in the vehicle frame, moved by `T`. */
std::vector<Eigen::Vector3d> vehiclePoints(const LidarCloud& c, const mrpt::poses::CPose3D& T = {})
{
	const mrpt::poses::CPose3D sensor = T + mrpt::poses::CPose3D(c.sensor_pose_on_vehicle);
	std::vector<Eigen::Vector3d> out;
	out.reserve(c.points_sensor.size());
	for (const auto& p : c.points_sensor)
	{
		double x, y, z;
		sensor.composePoint(p.x(), p.y(), p.z(), x, y, z);
		out.emplace_back(x, y, z);
	}
	return out;
}

/** Points from above, x forward drawn up, within 40 m of the vehicle. */
void drawCloud(cv::Mat& img, const cv::Rect& box, const std::vector<std::pair<std::vector<Eigen::Vector3d>, cv::Scalar>>& layers,
			   const std::string& title)
{
	cv::rectangle(img, box, kGrey, 1);
	const double range = 40, s = std::min(box.width, box.height) / (2 * range);
	const cv::Point c(box.x + box.width / 2, box.y + box.height / 2);
	for (const auto& [points, colour] : layers)
		for (const auto& p : points)
		{
			if (std::abs(p.x()) > range || std::abs(p.y()) > range || p.z() < -1.5) continue;
			const cv::Point q(c.x - int(p.y() * s), c.y - int(p.x() * s));
			if (box.contains(q)) img.at<cv::Vec3b>(q) = cv::Vec3b(uchar(colour[0]), uchar(colour[1]), uchar(colour[2]));
		}
	cv::drawMarker(img, c, kBlack, cv::MARKER_TRIANGLE_UP, 10, 2);
	text(img, title, cv::Point(box.x + 6, box.y + 18), 0.45);
}
}  // namespace

namespace
{
/** Reads up to the later of two frames (stopping there) and, when both
 * have stereo pairs and `verify`, re-runs the video verification. */
LoopEvidence gather(size_t query, size_t match, bool verify, const std::string& rawlog, const std::string& config)
{
	LoopEvidence e;
	if (rawlog.empty())
	{
		e.unavailable = "images and clouds unavailable: the run's rawlog is missing";
		return e;
	}
	struct Done
	{
	};
	try
	{
		const auto cfg = openAppConfig(config.empty() || !std::filesystem::exists(config) ? defaultConfigPath() : config);
		LoopDetectorSettings settings;
		settings.load(*cfg);
		try
		{
			DriveReader(rawlog, settings.reading).read([&](SensorFrame& f) {
				if (f.index == query) e.query = f;
				if (f.index == match) e.match = f;
				if (e.query && e.match) throw Done{};
			});
		}
		catch (const Done&)
		{
		}
		if (!e.query || !e.match)
		{
			e.unavailable = "frame " + std::to_string(e.query ? match : query) + " is not in " + rawlog;
			return e;
		}
		if (verify && e.query->stereo && e.match->stereo)
		{
			const auto video = makeStreamFeatures("video", settings.vdlsd, settings.sift);
			e.query_video = video->extract(*e.query).value().located;
			e.match_video = video->extract(*e.match).value().located;
			e.video = GeometricVerifier(settings.verification.forStream("video")).verify(e.query_video, e.match_video);
		}
	}
	catch (const std::exception& ex)
	{
		e.unavailable = std::string("images and clouds unavailable: ") + ex.what();
	}
	return e;
}
}  // namespace

LoopEvidence gatherLoopEvidence(const RunLoop& loop, const std::string& rawlog, const std::string& config)
{
	LoopEvidence e = gather(loop.query_frame, loop.match_frame, true, rawlog, config);
	e.loop = &loop;
	return e;
}

LoopEvidence gatherFrameEvidence(size_t frame, const std::string& rawlog, const std::string& config)
{
	LoopEvidence e = gather(frame, frame, false, rawlog, config);
	e.match.reset();
	return e;
}

void drawLoopInspector(const LoopEvidence& e, int width, int height, cv::Mat& img)
{
	img.create(height, width, CV_8UC3);
	img.setTo(kWhite);
	if (!e.loop && !e.query)
	{
		text(img, e.unavailable.empty() ? "no loop selected (click a loop, or press n / p)" : e.unavailable,
			 cv::Point(20, 40), 0.6, e.unavailable.empty() ? kBlack : kRed);
		return;
	}
	if (!e.loop)
	{
		// One frame: its left image and its cloud.
		const int image_h = height * 2 / 5;
		text(img, "frame " + std::to_string(e.query->index), cv::Point(6, 18));
		if (e.query->stereo) paste(e.query->stereo->left, img, cv::Rect(0, 24, width / 2 - 4, image_h - 24));
		if (e.query->lidar)
			drawCloud(img, cv::Rect(0, image_h + 4, width / 3 - 4, height * 2 / 5 - 8), {{vehiclePoints(*e.query->lidar), kBlue}},
					  "cloud");
		return;
	}
	const RunLoop& l = *e.loop;
	const int image_h = height * 2 / 5, cloud_h = height * 2 / 5, half = width / 2;
	const cv::Rect left_box(0, 24, half - 4, image_h - 24), right_box(half + 4, 24, half - 4, image_h - 24);
	text(img, "query frame " + std::to_string(l.query_frame), cv::Point(6, 18));
	text(img, "match frame " + std::to_string(l.match_frame), cv::Point(half + 10, 18));
	if (!e.unavailable.empty())
		text(img, e.unavailable, cv::Point(10, image_h / 2), 0.5, kRed);
	else if (e.query->stereo && e.match->stereo)
	{
		const double sq = paste(e.query->stereo->left, img, left_box);
		const double sm = paste(e.match->stereo->left, img, right_box);
		if (e.video)
			for (const auto& [qi, mi] : e.video->inlier_pairs)
			{
				// A guided match's query keypoint may be image-only: its pixel
				// is where it was seen.
				if (qi >= e.query_video.keypointCount() || mi >= e.match_video.size()) continue;
				std::optional<cv::Point2d> pq;
				if (qi < e.query_video.size())
					pq = project(*e.query->stereo, e.query_video.positions[qi]);
				else
					pq = cv::Point2d(e.query_video.keypointPixel(qi).x(), e.query_video.keypointPixel(qi).y());
				const auto pm = project(*e.match->stereo, e.match_video.positions[mi]);
				if (!pq || !pm) continue;
				const cv::Point a(left_box.x + int(pq->x * sq), left_box.y + int(pq->y * sq));
				const cv::Point b(right_box.x + int(pm->x * sm), right_box.y + int(pm->y * sm));
				cv::line(img, a, b, kGreen, 1, cv::LINE_AA);
				cv::circle(img, a, 3, kGreen, 1, cv::LINE_AA);
				cv::circle(img, b, 3, kGreen, 1, cv::LINE_AA);
			}
	}
	else
		text(img, "no stereo pair in these frames", cv::Point(10, image_h / 2), 0.5, kRed);

	const int third = width / 3, top = image_h + 4;
	const cv::Rect a(0, top, third - 4, cloud_h - 8), b(third, top, third - 4, cloud_h - 8),
		c(2 * third, top, third - 4, cloud_h - 8);
	if (e.unavailable.empty() && e.query->lidar && e.match->lidar)
	{
		const auto q = vehiclePoints(*e.query->lidar), m = vehiclePoints(*e.match->lidar);
		const auto moved = vehiclePoints(*e.query->lidar, mrpt::poses::CPose3D(l.T_match_query));
		drawCloud(img, a, {{q, kBlue}}, "query cloud");
		drawCloud(img, b, {{m, kGrey}}, "match cloud");
		// The match over the moved query: where they agree, the grey covers the red.
		drawCloud(img, c, {{moved, kRed}, {m, cv::Scalar(60, 60, 60)}}, "query moved onto the match (red)");
	}
	else
		text(img, e.unavailable.empty() ? "no lidar scan in these frames" : "clouds unavailable", cv::Point(10, top + 30),
			 0.5, kRed);

	char line[256];
	int y = image_h + cloud_h + 22;
	std::snprintf(line, sizeof line, "%s loop, FAB-MAP probability %.6f, %zu inliers: %s", l.stream.c_str(),
				  l.probability, l.inliers, l.accepted ? "ACCEPTED" : "rejected");
	text(img, line, cv::Point(10, y), 0.55, l.accepted ? kRed : kGreen);
	y += 22;
	if (!l.reason.empty()) text(img, "reason: " + l.reason, cv::Point(10, y)), y += 22;
	const auto& T = l.T_match_query;
	std::snprintf(line, sizeof line, "T_match_query: x %.3f y %.3f z %.3f m, yaw %.2f pitch %.2f roll %.2f deg", T.x, T.y,
				  T.z, T.yaw * 180 / M_PI, T.pitch * 180 / M_PI, T.roll * 180 / M_PI);
	text(img, line, cv::Point(10, y));
	y += 22;
	if (e.video)
	{
		std::snprintf(line, sizeof line, "video re-verified: %zu matches, %zu inliers drawn (%s)", e.video->matches,
					  e.video->inliers, e.video->reason.c_str());
		text(img, line, cv::Point(10, y), 0.5, kGrey);
	}
}

}  // namespace placerec
