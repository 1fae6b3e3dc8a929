/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/RoadMap.h>
#include <placerec/sim/StreetNetwork.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace placerec::sim
{
/** What a surface is made of: decides its lidar reflectivity, whether the
 * lidar sees through it now and then (foliage), and how it is drawn. */
enum class Material : uint8_t
{
	Pavement,
	Kerb,
	Facade,
	Roof,
	CarBody,
	CarGlass,
	Pole,
	Trunk,
	Foliage,
	Fence,
	Sign,
	/** Straw bales. */
	Hay,
	/** Pedestrians. */
	Clothing
};
const char* materialName(Material m);

using Rgb = std::array<uint8_t, 3>;

/** A box standing on z0, rotated by `yaw` about the vertical through its
 * centre: buildings, sidewalk slabs, cars, fence rails. */
struct Box
{
	double cx = 0, cy = 0, z0 = 0;
	double half_x = 0, half_y = 0, height = 0;
	double yaw = 0;
	Material material = Material::Facade;
	Rgb colour{128, 128, 128};
	/** Index into World::buildings when this box is a building, else -1. */
	int building = -1;
};

/** A vertical cylinder: poles, trunks, fence posts. */
struct Cylinder
{
	double cx = 0, cy = 0, z0 = 0, z1 = 0, radius = 0;
	Material material = Material::Pole;
	Rgb colour{90, 90, 90};
};

/** A sphere: tree crowns, lamp heads. */
struct Sphere
{
	double cx = 0, cy = 0, cz = 0, radius = 0;
	Material material = Material::Foliage;
	Rgb colour{40, 90, 30};
};

/** Everything of some part of a scene, as the ray caster and the renderer
 * take it: the things that come and go (SceneChanges::at) at one instant. */
struct Primitives
{
	std::vector<Box> boxes;
	std::vector<Cylinder> cylinders;
	std::vector<Sphere> spheres;
	bool empty() const { return boxes.empty() && cylinders.empty() && spheres.empty(); }
};

/** How high town sidewalks stand above the road. */
constexpr double kTownKerbHeightM = 0.15;

/** A car's size and paint, parked or driving. */
struct CarLook
{
	double length_m = 4.4, width_m = 1.8;
	Rgb colour{200, 200, 205};
};

/** A car as boxes: the body 0.25 - 1.1 m above the ground and a glass
 * cabin on it, centred at (cx, cy) on ground height `z`, facing `yaw`. */
void appendCar(const CarLook& look, double cx, double cy, double z, double yaw, std::vector<Box>& out);

/** A space beside a kerb where a car may be parked, facing the traffic of
 * its side. Who parks there when is SceneChanges'; `first` is the car
 * there when the day's drives begin, if any. */
struct ParkingSpace
{
	double cx = 0, cy = 0, yaw = 0;
	std::optional<CarLook> first;
};

/** How a building's facade looks; two buildings with the same style look
 * alike (the world's deliberate look-alikes). */
struct FacadeStyle
{
	uint64_t seed = 0;
	Rgb wall{180, 160, 140};
	bool brick = false;
	/** Weatherboarding: horizontal planks (farm houses and barns). */
	bool planks = false;
	double floor_height_m = 3.0, window_spacing_m = 3.0;
	double window_width_m = 1.2, window_height_m = 1.5;
	bool shop_front = false;
};

struct Building
{
	size_t box = 0;
	FacadeStyle style;
	/** The building this one was made to look like, or -1. */
	int twin_of = -1;
};

/** Gentle relief: a sum of plane waves, zero in the urban profile. */
struct Terrain
{
	struct Wave
	{
		double amplitude_m, kx, ky, phase;
	};
	std::vector<Wave> waves;

	double height(double x, double y) const;
	/** dh/dx, dh/dy. */
	std::array<double, 2> gradient(double x, double y) const;
	/** An upper bound of |gradient|, for ray marching. */
	double maxSlope() const;
	double maxHeight() const;
};

/** What grows on a field (the ground inside a block of the rural street
 * network): decides how the ground is drawn. */
enum class GroundCover : uint8_t
{
	Meadow,
	Pasture,
	Wheat,
	Ploughed,
	CropRows
};

const char* groundCoverName(GroundCover c);

/** A field: the ground inside a closed outline (anticlockwise). */
struct Field
{
	std::vector<Point2> outline;
	GroundCover cover = GroundCover::Meadow;
	/** Direction of the furrows or crop rows, radians. */
	double row_direction = 0;
};

/** Which field (index into `fields`) contains the point, or -1. */
int fieldAt(const std::vector<Field>& fields, double x, double y);

enum class Profile
{
	Urban,
	Rural,
	Lighting
};
const char* profileName(Profile p);
/** Throws std::invalid_argument naming the valid profiles. */
Profile parseProfile(const std::string& name);

struct WorldOptions
{
	Profile profile = Profile::Urban;
	uint64_t seed = 1;
	/** Target length of the whole route; sizes the street network. */
	double route_length_m = 3000;
};

/** A procedurally generated world: the seed's street network
 * (generateStreetNetwork), its terrain, and everything standing along both
 * sides of every street. Frame: x east, y north, z up, metres. */
struct World
{
	Profile profile = Profile::Urban;
	uint64_t seed = 0;
	/** The route length the network was sized for (Route plans on it). */
	double route_length_m = 3000;
	double road_width_m = 8;
	double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
	Terrain terrain;
	StreetNetwork network;
	/** Distance to the nearest carriageway over the world's bounds. */
	RoadMap road_map;
	std::vector<Box> boxes;
	std::vector<Cylinder> cylinders;
	std::vector<Sphere> spheres;
	std::vector<Building> buildings;
	/** Urban profiles: the parking spaces along the kerbs; the cars in
	 * them come and go (SceneChanges), so they are not among `boxes`. */
	std::vector<ParkingSpace> parking;
	/** Rural profiles: the fields between the roads; the ground elsewhere
	 * is meadow. */
	std::vector<Field> fields;
	bool clouds = true;
};

/** The same options always give the same world. */
World generateWorld(const WorldOptions& options);

}  // namespace placerec::sim
