/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace placerec
{
/** Points standing on the ground that touch, seen from above: their
 * members' indices, how far the cluster reaches across (the diagonal of its
 * extent along its own main axis and across it, so a car parked at any
 * angle measures the same) and its highest point. */
struct GroundCluster
{
	std::vector<size_t> members;
	double across_m = 0;
	float top_m = 0;
};

/** The clusters of `points` (x, y on the ground, z up): points whose
 * `cell_m` squares on the ground are 8-connected are one cluster. The
 * clusters come in a fixed order (of their first member), so results are
 * reproducible. */
std::vector<GroundCluster> groundClusters(const std::vector<Eigen::Vector3f>& points, double cell_m);

/** The largest thing that comes and goes between two visits of a place:
 * parked and passing cars, pedestrians. A cluster (neighbours within
 * `cell_m` on the ground) no longer than `length_m` across and no higher
 * than `height_m` above the road is one of them; walls, hedges, poles and
 * tree crowns are longer or higher. Zero length: nothing is movable. */
struct MovableSize
{
	double length_m = 0, height_m = 0;
	double cell_m = 0.5;

	bool enabled() const { return length_m > 0; }
	bool fits(const GroundCluster& c) const
	{
		return enabled() && c.across_m <= length_m && c.top_m <= height_m;
	}
};

}  // namespace placerec
