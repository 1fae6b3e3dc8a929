/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/StreetAxis.h>
#include <placerec/sim/World.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

namespace placerec::sim
{
class Route;

/** How much of a world comes and goes between two visits of a place. */
struct SceneChangeOptions
{
	/** Off: the cars parked when the day begins stay all day, and nothing
	 * moves (the scene of every visit is the same). */
	bool enabled = true;
	/** Mean time a car stays in a parking space (exponential); spaces stay
	 * empty for as long again as keeps a third of them taken. */
	double parking_stay_s = 600;
	/** Mean time between two vehicles entering a street in one direction
	 * (Poisson arrivals); 0: the profile's (towns 30 s, farmland 120 s). */
	double traffic_headway_s = 0;
	/** Mean time between two pedestrians setting off along one side of a
	 * street; 0: the profile's (towns 12 s, farmland none). */
	double pedestrian_headway_s = 0;
};

/** The vehicle's own drive: the route it drives from `start_s` (time of
 * day, seconds), so that no other vehicle or pedestrian is placed where it
 * would run into it. */
struct OwnDrive
{
	const Route* route = nullptr;
	double start_s = 0;
};

enum class TransientKind : uint8_t
{
	ParkedCar,
	/** A car driving along one street in its lane. */
	Vehicle,
	Pedestrian
};

/** One thing that is there for a while: a car parked in a space, or a car
 * or pedestrian passing along one street, from one end to the other. */
struct Transient
{
	TransientKind kind = TransientKind::ParkedCar;
	/** Time of day (seconds) it appears and goes. */
	double begin_s = 0, end_s = 0;
	/** Parked: where it stands. */
	double x = 0, y = 0, yaw = 0;
	/** Moving: along `street` (from its `to` end when `reversed`), at
	 * `offset_m` to the left of its direction of travel, from the street's
	 * start at begin_s, at `speed_mps`. */
	int street = -1;
	bool reversed = false;
	double offset_m = 0, speed_mps = 0;
	/** Moving: the path it follows (SceneChanges' own: the street's centre
	 * line offset by offset_m, in the direction of travel). */
	int path = -1;
	CarLook car;
	/** Pedestrians: height and clothes. */
	double height_m = 1.75;
	Rgb clothes{60, 60, 80};
};

/** What in a world changes with time: the cars in its parking spaces
 * (each space an alternating renewal of stays and empty spells, every new
 * car a new look), vehicles in both lanes of every street and pedestrians
 * on the sidewalks, each passing from one end of a street to the other.
 * Every number is drawn from the world seed's own streams, so the same
 * world, options and drives give the same changes. Passages that would
 * meet the vehicle's own drive are left out. */
class SceneChanges
{
   public:
	SceneChanges(const World& world, const SceneChangeOptions& options, const std::vector<OwnDrive>& drives);

	/** Everything there at time of day `t_s` within `radius_m` of (x, y),
	 * as boxes, cylinders and spheres in the world frame. */
	Primitives at(double t_s, double x, double y, double radius_m) const;

	const std::vector<Transient>& transients() const { return m_transients; }
	/** Passages left out because they would have met the vehicle. */
	size_t withdrawn() const { return m_withdrawn; }
	/** The options, the profile's headways in place of zeros. */
	const SceneChangeOptions& options() const { return m_opts; }

	/** Where a moving transient is at `t_s` (x, y, yaw), or the parked
	 * one's place. */
	std::array<double, 3> poseAt(const Transient& tr, double t_s) const;

   private:
	void parkedCars(double from_s, double to_s);
	void passages(TransientKind kind, double headway_s, double from_s, double to_s);
	bool meetsOwnDrive(const Transient& tr) const;
	/** The path along `street` (reversed or not) `left` metres left of the
	 * direction of travel: made once, shared by all who follow it. */
	int pathFor(int street, bool reversed, double left);

	const World& m_world;
	SceneChangeOptions m_opts;
	std::vector<OwnDrive> m_drives;
	std::vector<StreetAxis> m_paths;
	std::map<std::tuple<int, bool, long>, int> m_path_index;
	std::vector<Transient> m_transients;
	size_t m_withdrawn = 0;
};

/** A person of `height_m` standing at (x, y) on ground height `z`:
 * body and legs as a cylinder, the head a sphere. */
void appendPedestrian(double x, double y, double z, double height_m, const Rgb& clothes, Primitives& out);

}  // namespace placerec::sim
