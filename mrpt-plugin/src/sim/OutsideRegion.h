/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/RoadMap.h>

#include <array>
#include <cstdint>
#include <vector>

namespace placerec::sim
{
/** The ground outside a street network: the cells of a raster over
 * `bounds` (min x, min y, max x, max y) that can be reached from the
 * raster's edge without crossing a carriageway. A block's ground, enclosed
 * by its streets, is not in it; the land beyond the outermost streets, and
 * the mouths of dead ends and of corners that open outwards, are. */
class OutsideRegion
{
   public:
	OutsideRegion(const RoadMap& roads, const std::array<double, 4>& bounds, double cell_m = 1.0);

	/** Whether (x, y) lies outside the network (false off the raster). */
	bool contains(double x, double y) const;

   private:
	double m_x0, m_y0, m_cell;
	int m_nx, m_ny;
	std::vector<uint8_t> m_outside;
};

}  // namespace placerec::sim
