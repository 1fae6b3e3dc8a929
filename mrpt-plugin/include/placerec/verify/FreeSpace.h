/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <placerec/core/GroundClusters.h>

#include <vector>

namespace placerec
{
/** Where a scan's rays ended: for each cell of azimuth and elevation seen
 * from the sensor, the nearest return in it. A lidar's ray passes through
 * empty space up to its return, so space nearer than the return along that
 * direction was seen to be empty: what freeSpaceConflicts asks of another
 * scan's points. Points seen from elsewhere (a local map's neighbour sweeps) only
 * make a cell's nearest return nearer, so they never claim space empty that
 * the sensor did not see empty. */
class RayEnds
{
   public:
	/** `points` and `origin` (the sensor) in one frame; cells of `cell_deg`
	 * in azimuth and elevation, elevations within +-60 degrees. */
	RayEnds(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin, double cell_deg = 1.0);

	/** The nearest return around the direction of `p` (this cell and its
	 * eight neighbours, so that an edge or a pole between cells is not seen
	 * through), or a negative value where none of them has a return. */
	float nearestReturnAround(const Eigen::Vector3f& p) const;
	const Eigen::Vector3f& origin() const { return m_origin; }

   private:
	/** The cell (row, column) in the direction of `p` from the sensor, and
	 * its range; false where `p` is at the sensor or outside the elevations
	 * kept. */
	bool cellOf(const Eigen::Vector3f& p, int& row, int& col, float& range) const;
	Eigen::Vector3f m_origin;
	double m_cell_rad;
	int m_rows, m_cols;
	std::vector<float> m_nearest;	 ///< row-major; +inf where empty
};

/** The query's structure points that the match scan saw through: a point
 * moved into the match frame by T_match_query conflicts when, around its
 * direction from the match's sensor, every return lies farther than the
 * point by more than `margin_m` plus `margin_per_m` of its range. Two
 * aligned scans of the same place leave each other's surfaces where their
 * rays end; a repeated street or a junction matched the wrong way round
 * puts the query's trees and walls where the match's rays went through. */
struct FreeSpaceConflicts
{
	size_t checked = 0;	 ///< structure points with a return around their direction
	/** Conflicting points, less those of `movable` clusters. */
	size_t conflicts = 0;
	/** Conflicting points in clusters the size of a car or a person
	 * standing on the road (MovableSize): what came between the two
	 * visits, not what a wrong pose misplaced. */
	size_t movable = 0;
	double fraction() const { return checked ? double(conflicts) / double(checked) : 0.0; }
	/** With the movable clusters counted too. */
	double fractionWithMovable() const { return checked ? double(conflicts + movable) / double(checked) : 0.0; }
};

/** Query points in the query's vehicle frame (road at z = 0). */
FreeSpaceConflicts freeSpaceConflicts(
	const RayEnds& match, const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& T_match_query,
	double structure_height_m, double margin_m, double margin_per_m, const MovableSize& movable = {});

}  // namespace placerec
