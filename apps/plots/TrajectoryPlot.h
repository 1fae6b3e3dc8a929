/* Multi-sensor place recognition (placerec). */
#pragma once

#include "PlotColour.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cv
{
class Mat;
}

namespace placerec
{
/** Loops (query, match) drawn in one colour: a dot at the query frame and
 * a line to the match (none where match == query: a frame marker). */
struct LoopLayer
{
	std::string label;
	unsigned colour = plot_colour::kRed;
	std::vector<std::pair<size_t, size_t>> loops;
};

/** What a trajectory plot shows: the drive from above (x east, y north). */
struct TrajectoryPlotData
{
	/** Each frame's position; frames without one are not drawn. */
	std::vector<std::optional<Eigen::Vector2d>> positions;
	/** Drawn in order, later layers on top; frames in no layer are small
	 * dots of `base_colour`. */
	std::vector<LoopLayer> layers;
	std::string base_label = "no detection";
	unsigned base_colour = plot_colour::kBlue;
	std::string title;
};

/** The detect run's picture: blue frames without a detection, green loops
 * rejected by verification, red accepted loops (on top). */
TrajectoryPlotData detectionPlot(
	std::vector<std::optional<Eigen::Vector2d>> positions, std::vector<std::pair<size_t, size_t>> accepted,
	std::vector<std::pair<size_t, size_t>> rejected, std::string title);

/** Equal scale on both axes, a scale bar and a legend. Written as PNG
 * under a temporary name, then renamed. */
void writeTrajectoryPlot(const std::string& path, const TrajectoryPlotData& data, int size_px = 1000);

/** A scale bar's length for a view `span` wide: 1, 2 or 5 times a power
 * of ten, the largest within a fifth of the span. */
double scaleBarLength(double span);

/** Encodes an 8-bit BGR image as PNG and writes it atomically; throws
 * std::runtime_error naming the file on failure. */
void writePng(const std::string& path, const cv::Mat& bgr);

}  // namespace placerec
