/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace placerec
{
/** What trajectory.png shows: the drive from above (x east, y north),
 * as the paper's figures 4 and 9 do. */
struct TrajectoryPlotData
{
	/** Each frame's position (ground truth where known, else the optimised
	 * estimate); frames without one are not drawn. */
	std::vector<std::optional<Eigen::Vector2d>> positions;
	/** (query, match) frames: accepted loops, drawn red, and tentative loops
	 * that verification rejected, drawn green. */
	std::vector<std::pair<size_t, size_t>> accepted, rejected;
	std::string title;
};

/** Frames without a detection are blue dots; an accepted loop is a red dot
 * at its query frame and a red line to its match; a rejected one the same
 * in green. Equal scale on both axes, a scale bar and a legend. Written as
 * PNG under a temporary name, then renamed. */
void writeTrajectoryPlot(const std::string& path, const TrajectoryPlotData& data, int size_px = 1000);

}  // namespace placerec
