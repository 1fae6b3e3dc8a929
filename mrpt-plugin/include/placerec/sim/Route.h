/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <placerec/sim/World.h>

#include <string>
#include <vector>

namespace placerec::sim
{
/** One leg of the route: a loop around a group of blocks, and how it
 * relates to the legs before it (for world.json and the tests). */
struct RouteLeg
{
	std::string name;
	std::string note;
	double start_m = 0, end_m = 0;
};

/** The driven path, sampled by arc length, with a speed profile: slower
 * through the corners, cruising on the straights. Driving keeps right of
 * the road's centre line, so a street driven the other way is seen from
 * the other lane, as on a real road. */
class Route
{
   public:
	Route(const World& world, double cruise_speed_mps);

	double length() const { return m_cumulative.back(); }
	double duration() const { return m_time.back(); }
	/** The vehicle's pose at time t (from the start): on the terrain, with
	 * the pitch and roll of its slope. */
	mrpt::math::TPose3D poseAt(double t_s) const;
	const std::vector<RouteLeg>& legs() const { return m_legs; }
	/** Corner points of the centre-line path, grid coordinates times the
	 * block size (for world.json). */
	const std::vector<std::array<double, 2>>& waypoints() const { return m_waypoints; }

   private:
	void addLoop(const std::string& name, const std::string& note,
				 const std::vector<std::array<int, 2>>& corners);
	void sample(double lane_offset_m, double corner_radius_m);
	double arcLengthAt(double t_s) const;
	/** The first dense sample beyond arc length s, within [1, samples). */
	size_t sampleAfter(double s) const;

	const World& m_world;
	double m_speed;
	std::vector<std::array<double, 2>> m_waypoints;
	std::vector<RouteLeg> m_legs;
	/** Index into m_waypoints of each leg's first waypoint. */
	std::vector<size_t> m_leg_marks;
	// Dense path: position, cumulative length, time at each sample.
	std::vector<std::array<double, 2>> m_points;
	std::vector<double> m_cumulative, m_time;
};

}  // namespace placerec::sim
