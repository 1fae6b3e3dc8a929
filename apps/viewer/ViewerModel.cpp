/* Multi-sensor place recognition (placerec). */
#include "ViewerModel.h"

#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>

#include "TrajectoryPlot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace placerec
{
namespace
{
namespace fs = std::filesystem;

using namespace plot_colour;

/** A trajectory file of the run, or an empty one with the reason noted. */
Trajectory optionalTrajectory(const std::string& path, const std::string& what, std::vector<std::string>& problems)
{
	if (path.empty() || !fs::exists(path))
	{
		problems.push_back("no " + what + (path.empty() ? "" : " (" + path + " is missing)"));
		return {};
	}
	try
	{
		return readTumTrajectory(path);
	}
	catch (const std::exception& e)
	{
		problems.push_back(what + " unreadable: " + e.what());
		return {};
	}
}
}  // namespace

ViewerModel ViewerModel::load(const std::string& run_dir, const std::string& rawlog)
{
	ViewerModel m;
	m.m_run = readRunFolder(run_dir);
	m.m_filters = m.m_run.streams();
	m.m_filters.push_back("fused");
	m.m_odometry = optionalTrajectory(run_dir + "/trajectory_odometry.txt", "odometry trajectory", m.m_problems);
	m.m_optimised = optionalTrajectory(run_dir + "/trajectory_optimized.txt", "optimised trajectory", m.m_problems);
	if (!m.m_run.ground_truth.empty())
		m.m_ground_truth = optionalTrajectory(m.m_run.ground_truth, "ground truth", m.m_problems);
	m.m_rawlog = rawlog.empty() ? m.m_run.rawlog : rawlog;
	if (m.m_rawlog.empty())
		m.m_problems.push_back("the run names no rawlog: images and clouds are unavailable (give --rawlog)");
	else if (!fs::exists(m.m_rawlog))
	{
		m.m_problems.push_back("rawlog " + m.m_rawlog + " is missing: images and clouds are unavailable");
		m.m_rawlog.clear();
	}
	for (const auto& f : m.m_run.frames)
	{
		std::optional<mrpt::math::TPose3D> p;
		for (const Trajectory* t : {&m.m_ground_truth, &m.m_optimised, &m.m_odometry})
			if (!p) p = t->interpolate(f.timestamp_s, 1.0);
		m.m_positions.push_back(p ? std::optional<Eigen::Vector2d>(Eigen::Vector2d(p->x, p->y)) : std::nullopt);
		m.m_positions3d.push_back(p ? std::optional<Eigen::Vector3d>(Eigen::Vector3d(p->x, p->y, p->z)) : std::nullopt);
	}
	return m;
}

std::vector<FrameMark> ViewerModel::marks(const std::string& filter) const
{
	std::vector<FrameMark> out(frames(), FrameMark::NoLoop);
	for (const auto& l : m_run.loops)
	{
		FrameMark& mark = out[l.query_frame];
		if (filter == "fused")
		{
			if (l.stream == "fused" && l.accepted) mark = FrameMark::Accepted;
			else if (l.stream != "fused" && !l.accepted && mark == FrameMark::NoLoop) mark = FrameMark::Rejected;
		}
		else if (l.stream == filter)
			mark = l.accepted ? FrameMark::Accepted : (mark == FrameMark::Accepted ? mark : FrameMark::Rejected);
	}
	return out;
}

std::vector<const RunLoop*> ViewerModel::loops(const std::string& filter) const
{
	std::vector<const RunLoop*> out;
	for (const auto& l : m_run.loops)
		if (l.stream == filter) out.push_back(&l);
	std::stable_sort(out.begin(), out.end(), [](const RunLoop* a, const RunLoop* b) { return a->query_frame < b->query_frame; });
	return out;
}

void TopView::fit(const std::vector<std::optional<Eigen::Vector2d>>& positions)
{
	Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
	for (const auto& p : positions)
		if (p) lo = lo.cwiseMin(*p), hi = hi.cwiseMax(*p);
	if (!(lo.x() <= hi.x()))
	{
		centre.setZero();
		pixels_per_m = 1;
		return;
	}
	centre = (lo + hi) / 2;
	const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(1, 1));
	pixels_per_m = 0.9 * std::min(width / span.x(), height / span.y());
}

Eigen::Vector2d TopView::toScreen(const Eigen::Vector2d& w) const
{
	return {width / 2.0 + (w.x() - centre.x()) * pixels_per_m, height / 2.0 - (w.y() - centre.y()) * pixels_per_m};
}

Eigen::Vector2d TopView::toWorld(const Eigen::Vector2d& s) const
{
	return {centre.x() + (s.x() - width / 2.0) / pixels_per_m, centre.y() - (s.y() - height / 2.0) / pixels_per_m};
}

void TopView::zoomAt(const Eigen::Vector2d& screen, double factor)
{
	const Eigen::Vector2d anchor = toWorld(screen);
	pixels_per_m = std::clamp(pixels_per_m * factor, 1e-4, 1e4);
	centre += anchor - toWorld(screen);
}

void TopView::pan(double dx_px, double dy_px) { centre += Eigen::Vector2d(-dx_px, dy_px) / pixels_per_m; }

void drawTopView(const ViewerModel& model, const TopView& view, const TopViewOptions& o, cv::Mat& image)
{
	image.create(view.height, view.width, CV_8UC3);
	image.setTo(cv::Scalar(255, 255, 255));
	auto px = [&](const Eigen::Vector2d& w) {
		const Eigen::Vector2d s = view.toScreen(w);
		return cv::Point(int(std::lround(std::clamp(s.x(), -1e5, 1e5))), int(std::lround(std::clamp(s.y(), -1e5, 1e5))));
	};
	const cv::Rect inside(-50, -50, view.width + 100, view.height + 100);
	auto track = [&](const Trajectory& t, unsigned colour) {
		std::vector<cv::Point> pts;
		for (const auto& p : t.poses()) pts.push_back(px({p.pose.x, p.pose.y}));
		if (pts.size() > 1) cv::polylines(image, pts, false, bgr(colour), 1, cv::LINE_8);
	};
	if (o.odometry) track(model.odometry(), kOdometry);
	if (o.optimised) track(model.optimised(), kOptimised);
	if (o.ground_truth) track(model.groundTruth(), kGroundTruth);

	const auto& pos = model.positions();
	const auto marks = model.marks(o.filter);
	// Blue first, so that loops stay on top; dots off screen are skipped.
	for (const FrameMark pass : {FrameMark::NoLoop, FrameMark::Rejected, FrameMark::Accepted})
		for (size_t i = 0; i < pos.size(); i++)
		{
			if (marks[i] != pass || !pos[i]) continue;
			const cv::Point p = px(*pos[i]);
			if (!inside.contains(p)) continue;
			if (pass == FrameMark::NoLoop)
				cv::circle(image, p, 2, bgr(kBlue), cv::FILLED, cv::LINE_8);
			else
				cv::circle(image, p, 4, bgr(pass == FrameMark::Accepted ? kRed : kGreen), cv::FILLED, cv::LINE_8);
		}
	const auto loops = model.loops(o.filter);
	for (size_t k = 0; k < loops.size(); k++)
	{
		const RunLoop& l = *loops[k];
		if (!pos[l.query_frame] || !pos[l.match_frame]) continue;
		const bool selected = o.selected_loop && *o.selected_loop == k;
		if (!l.accepted && !selected) continue;
		cv::line(image, px(*pos[l.query_frame]), px(*pos[l.match_frame]), bgr(l.accepted ? kRed : kGreen),
				 selected ? 3 : 1, cv::LINE_AA);
		if (selected) cv::circle(image, px(*pos[l.query_frame]), 9, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
	}
	if (o.current_frame && *o.current_frame < pos.size() && pos[*o.current_frame])
		cv::circle(image, px(*pos[*o.current_frame]), 7, cv::Scalar(0, 160, 255), 2, cv::LINE_AA);

	const double bar = scaleBarLength(view.width / view.pixels_per_m);
	const cv::Point b0(20, view.height - 20), b1(20 + int(bar * view.pixels_per_m), view.height - 20);
	cv::line(image, b0, b1, bgr(kGrey), 2);
	char label[32];
	std::snprintf(label, sizeof label, bar >= 1 ? "%.0f m" : "%.2g m", bar);
	cv::putText(image, label, b0 + cv::Point(0, -7), cv::FONT_HERSHEY_SIMPLEX, 0.45, bgr(kGrey), 1, cv::LINE_AA);
	int y = 20;
	for (const auto& [text, colour] : {std::pair{"no loop", kBlue}, std::pair{"accepted loop", kRed},
									   std::pair{"rejected by verification", kGreen}})
	{
		cv::circle(image, cv::Point(view.width - 200, y - 4), 4, bgr(colour), cv::FILLED, cv::LINE_AA);
		cv::putText(image, text, cv::Point(view.width - 190, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, bgr(kGrey), 1,
					cv::LINE_AA);
		y += 18;
	}
	cv::putText(image, "filter: " + o.filter, cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
				cv::LINE_AA);
}

std::optional<size_t> loopNear(
	const ViewerModel& model, const TopView& view, const std::string& filter, const Eigen::Vector2d& screen,
	double radius_px)
{
	const auto loops = model.loops(filter);
	std::optional<size_t> best;
	double best_d = radius_px;
	for (size_t k = 0; k < loops.size(); k++)
	{
		const auto& p = model.positions()[loops[k]->query_frame];
		if (!p) continue;
		const double d = (view.toScreen(*p) - screen).norm();
		if (d <= best_d) best_d = d, best = k;
	}
	return best;
}

}  // namespace placerec
