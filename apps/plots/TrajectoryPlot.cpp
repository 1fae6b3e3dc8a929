/* Multi-sensor place recognition (placerec). */
#include "TrajectoryPlot.h"

#include <placerec/io/AtomicFile.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace placerec
{
namespace
{
const cv::Scalar kGrey = bgr(plot_colour::kGrey);
}  // namespace

double scaleBarLength(double span)
{
	const double target = span / 5, p = std::pow(10.0, std::floor(std::log10(target)));
	for (double m : {5.0, 2.0, 1.0})
		if (m * p <= target) return m * p;
	return p;
}

void writeTrajectoryPlot(const std::string& path, const TrajectoryPlotData& d, int size)
{
	cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
	double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
	for (const auto& p : d.positions)
		if (p)
		{
			x0 = std::min(x0, p->x()), x1 = std::max(x1, p->x());
			y0 = std::min(y0, p->y()), y1 = std::max(y1, p->y());
		}
	const int margin = 60, top = 50;
	if (x0 <= x1)
	{
		const double span = std::max({x1 - x0, y1 - y0, 1.0});
		const double scale = (size - 2 * margin) / span;
		const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
		auto px = [&](const Eigen::Vector2d& p) {
			return cv::Point(
				int(std::lround(size / 2 + (p.x() - cx) * scale)),
				int(std::lround(top / 2 + size / 2 - (p.y() - cy) * scale)));
		};
		auto at = [&](size_t frame) -> std::optional<cv::Point> {
			if (frame >= d.positions.size() || !d.positions[frame]) return std::nullopt;
			return px(*d.positions[frame]);
		};
		std::vector<char> marked(d.positions.size(), 0);
		for (const auto& layer : d.layers)
			for (const auto& l : layer.loops)
				if (l.first < marked.size()) marked[l.first] = 1;
		for (size_t i = 0; i < d.positions.size(); i++)
			if (const auto p = at(i); p && !marked[i]) cv::circle(img, *p, 2, bgr(d.base_colour), cv::FILLED, cv::LINE_AA);
		for (const auto& layer : d.layers)
			for (const auto& [q, m] : layer.loops)
			{
				const auto pq = at(q), pm = at(m);
				if (!pq) continue;
				if (pm && m != q) cv::line(img, *pq, *pm, bgr(layer.colour), 1, cv::LINE_AA);
				cv::circle(img, *pq, 4, bgr(layer.colour), cv::FILLED, cv::LINE_AA);
			}
		const double bar = scaleBarLength(span);
		const cv::Point b0(margin, size - 25), b1(margin + int(bar * scale), size - 25);
		cv::line(img, b0, b1, kGrey, 2);
		cv::putText(img, std::to_string(int(bar)) + " m", b0 + cv::Point(0, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, kGrey, 1,
					cv::LINE_AA);
	}
	cv::putText(img, d.title, cv::Point(15, 28), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
	std::vector<std::pair<std::string, unsigned>> legend{{d.base_label, d.base_colour}};
	for (const auto& layer : d.layers) legend.emplace_back(layer.label, layer.colour);
	int y = size - 15 - 20 * int(legend.size());
	for (const auto& [label, colour] : legend)
	{
		cv::circle(img, cv::Point(size - 230, y - 4), 4, bgr(colour), cv::FILLED, cv::LINE_AA);
		cv::putText(img, label, cv::Point(size - 220, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, kGrey, 1, cv::LINE_AA);
		y += 20;
	}
	writePng(path, img);
}

TrajectoryPlotData detectionPlot(
	std::vector<std::optional<Eigen::Vector2d>> positions, std::vector<std::pair<size_t, size_t>> accepted,
	std::vector<std::pair<size_t, size_t>> rejected, std::string title)
{
	TrajectoryPlotData d;
	d.positions = std::move(positions);
	// Rejected first, so accepted loops stay on top.
	d.layers.push_back({"rejected by verification", plot_colour::kGreen, std::move(rejected)});
	d.layers.push_back({"accepted loop", plot_colour::kRed, std::move(accepted)});
	d.title = std::move(title);
	return d;
}

void writePng(const std::string& path, const cv::Mat& img)
{
	std::vector<uchar> png;
	if (!cv::imencode(".png", img, png)) throw std::runtime_error(path + ": PNG encoding failed");
	AtomicOutputFile file(path);
	{
		std::ofstream out(file.temporaryPath(), std::ios::binary);
		out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
		out.flush();
		if (!out) throwWriteFailed(path);
	}
	file.commit();
}

}  // namespace placerec
