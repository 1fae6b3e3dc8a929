/* Multi-sensor place recognition (placerec). */
#include "ChartPlot.h"

#include "TrajectoryPlot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace placerec
{
namespace
{
/** A tick step of 1, 2 or 5 times a power of ten giving 4 to 10 ticks. */
double tickStep(double span)
{
	const double p = std::pow(10.0, std::floor(std::log10(span / 5)));
	for (double m : {1.0, 2.0, 5.0, 10.0})
		if (span / (m * p) <= 10) return m * p;
	return 10 * p;
}

std::string tickLabel(double v, double step)
{
	char s[32];
	const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
	std::snprintf(s, sizeof s, "%.*f", decimals, std::abs(v) < step / 2 ? 0.0 : v);
	return s;
}
}  // namespace

void writeChart(const std::string& path, const ChartData& c, int width, int height)
{
	cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
	const int left = 80, right = 30, top = 60, bottom = 70;
	const double sx = (width - left - right) / std::max(1e-12, c.x1 - c.x0);
	const double sy = (height - top - bottom) / std::max(1e-12, c.y1 - c.y0);
	auto px = [&](double x, double y) {
		return cv::Point(int(std::lround(left + (x - c.x0) * sx)), int(std::lround(height - bottom - (y - c.y0) * sy)));
	};
	const cv::Scalar grid(225, 225, 225), axis(60, 60, 60), black(0, 0, 0);
	const auto font = cv::FONT_HERSHEY_SIMPLEX;
	const double xs = tickStep(c.x1 - c.x0), ys = tickStep(c.y1 - c.y0);
	for (double x = std::ceil(c.x0 / xs - 1e-9) * xs; x <= c.x1 + 1e-9 * xs; x += xs)
	{
		cv::line(img, px(x, c.y0), px(x, c.y1), grid, 1);
		cv::putText(img, tickLabel(x, xs), px(x, c.y0) + cv::Point(-10, 20), font, 0.45, axis, 1, cv::LINE_AA);
	}
	for (double y = std::ceil(c.y0 / ys - 1e-9) * ys; y <= c.y1 + 1e-9 * ys; y += ys)
	{
		cv::line(img, px(c.x0, y), px(c.x1, y), grid, 1);
		cv::putText(img, tickLabel(y, ys), px(c.x0, y) + cv::Point(-55, 5), font, 0.45, axis, 1, cv::LINE_AA);
	}
	cv::rectangle(img, px(c.x0, c.y1), px(c.x1, c.y0), axis, 1);
	cv::putText(img, c.title, cv::Point(15, 25), font, 0.6, black, 1, cv::LINE_AA);
	cv::putText(img, c.x_label, cv::Point(left + (width - left - right) / 2 - 60, height - 20), font, 0.5, black, 1,
				cv::LINE_AA);
	cv::putText(img, c.y_label, cv::Point(10, top - 12), font, 0.5, black, 1, cv::LINE_AA);

	// Series, clipped to the plot area.
	cv::Mat area = img(cv::Rect(left, top, width - left - right + 1, height - top - bottom + 1));
	const cv::Point shift(-left, -top);
	for (const auto& s : c.series)
	{
		std::vector<cv::Point> pts;
		for (const auto& p : s.points) pts.push_back(px(p.x(), p.y()) + shift);
		if (pts.size() > 1) cv::polylines(area, pts, false, bgr(s.colour), s.thickness, cv::LINE_AA);
		if (s.markers || pts.size() == 1)
			for (const auto& p : pts) cv::circle(area, p, 4, bgr(s.colour), cv::FILLED, cv::LINE_AA);
	}
	int y = top + 25;
	for (const auto& s : c.series)
	{
		if (s.label.empty()) continue;
		cv::line(img, cv::Point(width - right - 260, y - 5), cv::Point(width - right - 235, y - 5), bgr(s.colour), 3);
		cv::putText(img, s.label, cv::Point(width - right - 228, y), font, 0.45, axis, 1, cv::LINE_AA);
		y += 20;
	}
	writePng(path, img);
}

std::vector<Eigen::Vector2d> histogramOutline(const std::vector<double>& values, double max, int bins)
{
	std::vector<double> count(size_t(std::max(1, bins)), 0);
	const double width = max / double(count.size());
	for (double v : values)
		count[size_t(std::clamp(int(std::floor(v / width)), 0, int(count.size()) - 1))] += 1;
	std::vector<Eigen::Vector2d> out{{0, 0}};
	for (size_t b = 0; b < count.size(); b++)
	{
		out.emplace_back(double(b) * width, count[b]);
		out.emplace_back(double(b + 1) * width, count[b]);
	}
	out.emplace_back(max, 0);
	return out;
}

}  // namespace placerec
