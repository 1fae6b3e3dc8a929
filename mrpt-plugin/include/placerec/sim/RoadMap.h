/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/StreetNetwork.h>

#include <vector>

namespace placerec::sim
{
/** How far each point of the ground is from the nearest carriageway: a
 * raster of the distance to the closest road's edge (negative on a road),
 * saturating at `reach_m`. What decides whether a building, a tree or a
 * parked car may stand somewhere, and what the lidar's ground returns are
 * made of. */
class RoadMap
{
   public:
	RoadMap() = default;
	RoadMap(const StreetNetwork& network, const std::array<double, 4>& bounds, double cell_m = 0.5,
			double reach_m = 30);

	/** Distance from (x, y) to the nearest road's edge, metres (negative on
	 * a road, `reach_m` far from every road or outside the raster). */
	double clearance(double x, double y) const;
	bool onRoad(double x, double y) const { return clearance(x, y) < 0; }

   private:
	double m_x0 = 0, m_y0 = 0, m_cell = 1, m_reach = 30;
	int m_nx = 0, m_ny = 0;
	std::vector<float> m_clearance;
};

}  // namespace placerec::sim
