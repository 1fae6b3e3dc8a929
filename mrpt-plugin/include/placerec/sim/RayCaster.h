/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/World.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace placerec::sim
{
/** What a ray hit first. `material` is nullopt for the terrain, whose
 * surface (grass, gravel, asphalt) is `on_road`. */
struct RayHit
{
	double range_m = 0;
	std::optional<Material> material;
	bool on_road = false;
};

/** Things there only now (SceneChanges::at) as the ray caster tries them:
 * each with its bounding sphere, found once for all the rays of a sweep.
 * Holds a reference: `primitives` must outlive it. */
class TransientScene
{
   public:
	explicit TransientScene(const Primitives& primitives);
	const Primitives& primitives() const { return m_primitives; }
	/** Centre and radius of each box, then each cylinder, then each
	 * sphere. */
	const std::vector<std::array<double, 4>>& bounds() const { return m_bounds; }

   private:
	const Primitives& m_primitives;
	std::vector<std::array<double, 4>> m_bounds;
};

/** Exact ray casting against a World: boxes, cylinders and spheres through
 * a uniform 2-D grid walked cell by cell along the ray, and the terrain
 * (a plane, or the wave relief by conservative sphere-tracing steps with the
 * terrain's slope bound). Thread-safe: cast() is const. */
class RayCaster
{
   public:
	explicit RayCaster(const World& world, double cell_m = 8.0);

	/** `skip_foliage`: the ray passes through tree crowns (gaps in the
	 * canopy). `transients`: things there only now (TransientScene),
	 * hit as well as the world's own. */
	std::optional<RayHit> cast(
		const double origin[3], const double direction[3], double max_range_m, bool skip_foliage = false,
		const TransientScene* transients = nullptr) const;

	/** Whether (x, y) lies on a road's carriageway. */
	bool onRoad(double x, double y) const;

   private:
	enum Kind : uint32_t
	{
		kBox = 0,
		kCylinder = 1u << 30,
		kSphere = 2u << 30
	};
	void insert(uint32_t ref, double x0, double y0, double x1, double y1);
	double primitiveHit(uint32_t ref, const double o[3], const double d[3], bool skip_foliage) const;
	double terrainHit(const double o[3], const double d[3], double t_max) const;

	const World& m_world;
	double m_cell, m_x0, m_y0;
	int m_nx, m_ny;
	std::vector<std::vector<uint32_t>> m_cells;
};

}  // namespace placerec::sim
