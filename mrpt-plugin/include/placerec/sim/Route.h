/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <placerec/sim/RoutePlan.h>
#include <placerec/sim/World.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace placerec::sim
{
/** One leg of the route (a block loop, the way to one, a drive out), as
 * the span of arc length it covers (for world.json and the tests). */
struct RouteLeg
{
	std::string name;
	std::string note;
	double start_m = 0, end_m = 0;
};

/** A stretch of the route at a place driven before, in arc length and
 * time: for a street, the whole traversal; for a crossing, the junction's
 * apex. The ground truth of what a place recogniser should find. */
struct RouteRevisit
{
	RevisitKind kind;
	/** Street index (street revisits) or junction index (crossings). */
	int where = 0;
	double start_m = 0, end_m = 0, earlier_start_m = 0, earlier_end_m = 0;
	/** Time from the earlier visit's end to this one's start. */
	double gap_s = 0;
};

/** How far right of a street's centre line traffic drives: the lane centre
 * of the vehicle's route and of the traffic around it (SceneChanges). */
inline double laneOffset(Profile p) { return p == Profile::Urban ? 1.8 : 1.5; }
/** The speed a profile's traffic cruises at when none is given. */
inline double profileCruiseSpeed(Profile p) { return p == Profile::Urban ? 8.0 : 11.0; }

/** The driven path of the world's route plan (planRoute on its network),
 * sampled by arc length, with a speed profile: cruising on the straights,
 * slowing so that the lateral acceleration stays under 2 m/s^2 through
 * corners and curves, braking and accelerating at 1.5 m/s^2. Driving keeps
 * right of the road's centre line, so a street driven the other way is seen
 * from the other lane, as on a real road. */
class Route
{
   public:
	Route(const World& world, double cruise_speed_mps);

	double length() const { return m_cumulative.back(); }
	double duration() const { return m_time.back(); }
	/** The vehicle's pose at time t (from the start): on the terrain, with
	 * the pitch and roll of its slope. */
	mrpt::math::TPose3D poseAt(double t_s) const;
	/** poseAt, and outside [0, duration()] the vehicle driving on at the
	 * speed and heading it has at that end: the drive starts and ends
	 * moving, so a sweep fired around its first or last frame reaches back
	 * before it or on after it (the odometry, which starts and ends with
	 * the frames, is carried on the same way by the reader). */
	mrpt::math::TPose3D poseAtExtended(double t_s) const;
	const std::vector<RouteLeg>& legs() const { return m_legs; }
	const RoutePlan& plan() const { return m_plan; }
	/** Every revisit, in route order (revisitsOf the plan, placed on the
	 * driven path). */
	std::vector<RouteRevisit> revisits() const;
	/** Points of the centre-line path: the plan's street polylines joined
	 * (for world.json). */
	const std::vector<std::array<double, 2>>& waypoints() const { return m_waypoints; }
	/** Time at which the route passes arc length s. */
	double timeAt(double s) const;

   private:
	void sample(double lane_offset_m, double corner_radius_m);
	void speedProfile();
	double arcLengthAt(double t_s) const;
	/** The first dense sample beyond arc length s, within [1, samples). */
	size_t sampleAfter(double s) const;
	/** sampleAfter(s), and where s lies between the sample before it (0)
	 * and it (1). */
	std::pair<size_t, double> between(double s) const;
	/** The path's point at arc length s, between the dense samples around
	 * it (the end points beyond either end). */
	std::array<double, 2> pointAt(double s) const;
	/** The path's tangent at arc length s, interpolated between the
	 * samples' tangents. */
	double headingAt(double s) const;

	const World& m_world;
	double m_speed;
	std::vector<std::array<double, 2>> m_waypoints;
	RoutePlan m_plan;
	std::vector<RouteLeg> m_legs;
	/** Index into m_waypoints of each plan step's first waypoint, and the
	 * arc length of each step's start (one more: the route's end). */
	std::vector<size_t> m_step_marks;
	std::vector<double> m_step_start_m;
	// Dense path: position, cumulative length, time at each sample.
	std::vector<std::array<double, 2>> m_points;
	std::vector<double> m_cumulative, m_time;
	/** Tangent at each sample, unwrapped (radians, continuous along the
	 * path). */
	std::vector<double> m_heading;
};

}  // namespace placerec::sim
