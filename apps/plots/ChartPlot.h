/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace placerec
{
/** A polyline of a chart: drawn through its points in order, with a dot
 * at each when `markers`. */
struct ChartSeries
{
	std::string label;
	unsigned colour = 0;  ///< 0xRRGGBB
	std::vector<Eigen::Vector2d> points;
	bool markers = false;
	int thickness = 2;
};

/** A chart with linear axes over [x0, x1] x [y0, y1]. */
struct ChartData
{
	std::string title, x_label, y_label;
	double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
	std::vector<ChartSeries> series;
};

/** Axes with ticks at 1, 2 or 5 times a power of ten, a grid, the series
 * and a legend; PNG, written atomically. */
void writeChart(const std::string& path, const ChartData& chart, int width_px = 900, int height_px = 650);

/** The outline of a histogram of `values` over `bins` equal bins of [0,
 * max): the step polyline of the counts (values at or above max count in
 * the last bin). */
std::vector<Eigen::Vector2d> histogramOutline(const std::vector<double>& values, double max, int bins);

}  // namespace placerec
