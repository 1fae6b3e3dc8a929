/* Multi-sensor place recognition (placerec). */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace placerec::sim
{
enum class Profile;

using Point2 = std::array<double, 2>;

/** A street between two junctions, as a centre-line polyline from the
 * junction `from` to the junction `to` (first and last points are theirs). */
struct Street
{
	int from = 0, to = 0;
	std::vector<Point2> points;
	double width_m = 8;
	bool gravel = false;
	/** Drivable only from `from` to `to` (the roundabout's ring). */
	bool one_way = false;

	double length() const;
};

/** One traversal direction of a street: 2 * street (+1 when driven from
 * `to` to `from`). */
using DirectedStreet = int;
inline int streetOf(DirectedStreet d) { return d / 2; }
inline bool isReversed(DirectedStreet d) { return d % 2 == 1; }
inline DirectedStreet reversedOf(DirectedStreet d) { return d ^ 1; }

/** A planar street network: junctions, dead ends and the streets between
 * them. Frame: x east, y north, metres. */
struct StreetNetwork
{
	std::vector<Point2> nodes;
	std::vector<Street> streets;
	/** The roundabout's centre and ring radius (radius 0: none). */
	Point2 roundabout_centre{0, 0};
	double roundabout_radius_m = 0;

	int startOf(DirectedStreet d) const;
	int endOf(DirectedStreet d) const;
	/** The directed street's centre line, in driving order. */
	std::vector<Point2> polyline(DirectedStreet d) const;
	double length(DirectedStreet d) const { return streets[std::size_t(streetOf(d))].length(); }
	bool drivable(DirectedStreet d) const { return !(streets[std::size_t(streetOf(d))].one_way && isReversed(d)); }
	/** Streets leaving each node, as directed streets, anticlockwise by
	 * the heading they leave at. */
	std::vector<std::vector<DirectedStreet>> outgoing() const;
	/** The bounded faces (city blocks) as closed anticlockwise cycles of
	 * directed streets; cycles that use a street twice (around a dead end)
	 * are left out. */
	std::vector<std::vector<DirectedStreet>> blocks() const;
	/** The network's outline as an anticlockwise cycle (the unbounded
	 * face, driven the other way round). */
	std::vector<DirectedStreet> boundary() const;
	/** Signed area enclosed by a closed cycle (positive: anticlockwise). */
	double area(const std::vector<DirectedStreet>& cycle) const;
	/** Number of streets at a node. */
	std::vector<int> degrees() const;
	/** Axis-aligned bounds of every centre line: min x, min y, max x, max y. */
	std::array<double, 4> bounds() const;
};

/** A network drawn from the seed, sized so that a route of about
 * `route_length_m` revisits much of it: a grid whose rows and columns are
 * spaced unevenly, rotated and jittered, with curved streets, diagonals that
 * make junctions of five or more arms, missing streets (T-junctions), dead
 * ends, and (urban) a roundabout. The lighting profile gets one block whose
 * perimeter is about the route length. Same arguments, same network. */
StreetNetwork generateStreetNetwork(Profile profile, uint64_t seed, double route_length_m);

}  // namespace placerec::sim
