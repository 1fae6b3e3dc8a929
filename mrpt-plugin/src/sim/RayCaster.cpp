/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/RayCaster.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace placerec::sim
{
namespace
{
constexpr double kNoHit = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

/** Entry distance of a ray into an axis-aligned box centred at the origin. */
double slabHit(const double o[3], const double d[3], const double half[3])
{
	double t0 = 0, t1 = kNoHit;
	for (int a = 0; a < 3; a++)
	{
		if (std::abs(d[a]) < kEps)
		{
			if (std::abs(o[a]) > half[a]) return kNoHit;
			continue;
		}
		double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
		if (ta > tb) std::swap(ta, tb);
		t0 = std::max(t0, ta);
		t1 = std::min(t1, tb);
		if (t0 > t1) return kNoHit;
	}
	return t0 > 0 ? t0 : kNoHit;  // a ray starting inside sees nothing
}
}  // namespace

RayCaster::RayCaster(const World& world, double cell_m) : m_world(world), m_cell(cell_m)
{
	const double margin = 50;
	m_x0 = world.min_x - margin;
	m_y0 = world.min_y - margin;
	m_nx = int(std::ceil((world.max_x + margin - m_x0) / m_cell));
	m_ny = int(std::ceil((world.max_y + margin - m_y0) / m_cell));
	m_cells.resize(size_t(m_nx) * m_ny);
	for (size_t i = 0; i < world.boxes.size(); i++)
	{
		const Box& b = world.boxes[i];
		const double r = std::hypot(b.half_x, b.half_y);
		insert(kBox | uint32_t(i), b.cx - r, b.cy - r, b.cx + r, b.cy + r);
	}
	for (size_t i = 0; i < world.cylinders.size(); i++)
	{
		const Cylinder& c = world.cylinders[i];
		insert(kCylinder | uint32_t(i), c.cx - c.radius, c.cy - c.radius, c.cx + c.radius, c.cy + c.radius);
	}
	for (size_t i = 0; i < world.spheres.size(); i++)
	{
		const Sphere& s = world.spheres[i];
		insert(kSphere | uint32_t(i), s.cx - s.radius, s.cy - s.radius, s.cx + s.radius, s.cy + s.radius);
	}
}

void RayCaster::insert(uint32_t ref, double x0, double y0, double x1, double y1)
{
	const int i0 = std::max(0, int((x0 - m_x0) / m_cell)), i1 = std::min(m_nx - 1, int((x1 - m_x0) / m_cell));
	const int j0 = std::max(0, int((y0 - m_y0) / m_cell)), j1 = std::min(m_ny - 1, int((y1 - m_y0) / m_cell));
	for (int j = j0; j <= j1; j++)
		for (int i = i0; i <= i1; i++) m_cells[size_t(j) * m_nx + i].push_back(ref);
}

bool RayCaster::onRoad(double x, double y) const { return m_world.road_map.onRoad(x, y); }

namespace
{
double boxHit(const Box& b, const double o[3], const double d[3])
{
	// Into the box's frame: centred, rotated by -yaw.
	const double c = std::cos(b.yaw), s = std::sin(b.yaw);
	const double px = o[0] - b.cx, py = o[1] - b.cy;
	const double lo[3] = {c * px + s * py, -s * px + c * py, o[2] - (b.z0 + b.height / 2)};
	const double ld[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
	const double half[3] = {b.half_x, b.half_y, b.height / 2};
	return slabHit(lo, ld, half);
}

double cylinderHit(const Cylinder& cy, const double o[3], const double d[3])
{
	const double px = o[0] - cy.cx, py = o[1] - cy.cy;
	const double a = d[0] * d[0] + d[1] * d[1];
	double best = kNoHit;
	if (a > kEps)
	{
		const double bq = px * d[0] + py * d[1];
		const double cq = px * px + py * py - cy.radius * cy.radius;
		const double disc = bq * bq - a * cq;
		if (disc >= 0)
		{
			const double t = (-bq - std::sqrt(disc)) / a;
			const double z = o[2] + t * d[2];
			if (t > 0 && z >= cy.z0 && z <= cy.z1) best = t;
		}
	}
	if (std::abs(d[2]) > kEps)	// top cap
	{
		const double t = (cy.z1 - o[2]) / d[2];
		const double x = px + t * d[0], y = py + t * d[1];
		if (t > 0 && t < best && x * x + y * y <= cy.radius * cy.radius) best = t;
	}
	return best;
}

double sphereHit(const Sphere& sp, const double o[3], const double d[3], bool skip_foliage)
{
	if (skip_foliage && sp.material == Material::Foliage) return kNoHit;
	const double px = o[0] - sp.cx, py = o[1] - sp.cy, pz = o[2] - sp.cz;
	const double bq = px * d[0] + py * d[1] + pz * d[2];
	const double cq = px * px + py * py + pz * pz - sp.radius * sp.radius;
	const double disc = bq * bq - cq;
	if (disc < 0) return kNoHit;
	const double t = -bq - std::sqrt(disc);
	return t > 0 ? t : kNoHit;
}

/** Whether the ray passes within the bounding sphere (centre, radius)
 * ahead of its origin (or starts within it): the cheap test before an
 * exact one. */
bool passesNear(const double o[3], const double d[3], const std::array<double, 4>& sphere)
{
	const double px = sphere[0] - o[0], py = sphere[1] - o[1], pz = sphere[2] - o[2];
	const double along = px * d[0] + py * d[1] + pz * d[2];
	const double r2 = sphere[3] * sphere[3], p2 = px * px + py * py + pz * pz;
	if (along < 0) return p2 <= r2;
	return p2 - along * along <= r2;
}

/** The nearest hit among the few primitives that change from frame to
 * frame, each tried only when the ray passes near it. */
double nearestTransient(const TransientScene& scene, const double o[3], const double d[3], bool skip_foliage,
						std::optional<Material>& material)
{
	const Primitives& p = scene.primitives();
	const auto& bounds = scene.bounds();
	double best = kNoHit;
	size_t k = 0;
	for (const Box& b : p.boxes)
		if (passesNear(o, d, bounds[k++]))
		{
			const double t = boxHit(b, o, d);
			if (t < best) best = t, material = b.material;
		}
	for (const Cylinder& c : p.cylinders)
		if (passesNear(o, d, bounds[k++]))
		{
			const double t = cylinderHit(c, o, d);
			if (t < best) best = t, material = c.material;
		}
	for (const Sphere& s : p.spheres)
		if (passesNear(o, d, bounds[k++]))
		{
			const double t = sphereHit(s, o, d, skip_foliage);
			if (t < best) best = t, material = s.material;
		}
	return best;
}
}  // namespace

TransientScene::TransientScene(const Primitives& primitives) : m_primitives(primitives)
{
	for (const Box& b : primitives.boxes)
		m_bounds.push_back({b.cx, b.cy, b.z0 + b.height / 2,
							std::sqrt(b.half_x * b.half_x + b.half_y * b.half_y + b.height * b.height / 4)});
	for (const Cylinder& c : primitives.cylinders)
	{
		const double h = (c.z1 - c.z0) / 2;
		m_bounds.push_back({c.cx, c.cy, c.z0 + h, std::sqrt(c.radius * c.radius + h * h)});
	}
	for (const Sphere& s : primitives.spheres) m_bounds.push_back({s.cx, s.cy, s.cz, s.radius});
}

double RayCaster::primitiveHit(uint32_t ref, const double o[3], const double d[3], bool skip_foliage) const
{
	const uint32_t kind = ref & (3u << 30), i = ref & ~(3u << 30);
	if (kind == kBox) return boxHit(m_world.boxes[i], o, d);
	if (kind == kCylinder) return cylinderHit(m_world.cylinders[i], o, d);
	return sphereHit(m_world.spheres[i], o, d, skip_foliage);
}

double RayCaster::terrainHit(const double o[3], const double d[3], double t_max) const
{
	const Terrain& terrain = m_world.terrain;
	if (terrain.waves.empty())
	{
		if (d[2] >= -kEps) return kNoHit;
		const double t = -o[2] / d[2];
		return t > 0 && t <= t_max ? t : kNoHit;
	}
	// Sphere tracing with the slope bound L: along the ray, the height
	// above ground shrinks at most at (L |d_xy| - d_z) per metre, so a step
	// of h / that rate cannot cross the surface.
	const double L = terrain.maxSlope();
	const double rate = L * std::hypot(d[0], d[1]) - d[2];
	const double top = terrain.maxHeight();
	double t = 0;
	double h = o[2] - terrain.height(o[0], o[1]);
	if (h <= 0) return kNoHit;
	for (int it = 0; it < 400 && t <= t_max; it++)
	{
		if (rate <= 0) return kNoHit;
		const double z = o[2] + t * d[2];
		if (d[2] >= 0 && z > top) return kNoHit;
		const double step = std::max(0.02, h / rate);
		const double tn = t + step;
		const double hn = o[2] + tn * d[2] - terrain.height(o[0] + tn * d[0], o[1] + tn * d[1]);
		if (hn <= 0)
		{
			// Bisect the crossing between t and tn.
			double a = t, b = tn;
			for (int k = 0; k < 20; k++)
			{
				const double m = (a + b) / 2;
				const double hm = o[2] + m * d[2] - terrain.height(o[0] + m * d[0], o[1] + m * d[1]);
				(hm > 0 ? a : b) = m;
			}
			return b <= t_max ? b : kNoHit;
		}
		t = tn;
		h = hn;
	}
	return kNoHit;
}

std::optional<RayHit> RayCaster::cast(
	const double o[3], const double d[3], double max_range_m, bool skip_foliage, const TransientScene* transients) const
{
	double best = kNoHit;
	uint32_t best_ref = 0;
	// Walk the grid cells the ray's ground track crosses (Amanatides-Woo),
	// stopping once the nearest hit lies before the current cell's exit.
	const double fx = (o[0] - m_x0) / m_cell, fy = (o[1] - m_y0) / m_cell;
	int i = int(std::floor(fx)), j = int(std::floor(fy));
	const int si = d[0] > 0 ? 1 : -1, sj = d[1] > 0 ? 1 : -1;
	const double dtx = std::abs(d[0]) > kEps ? m_cell / std::abs(d[0]) : kNoHit;
	const double dty = std::abs(d[1]) > kEps ? m_cell / std::abs(d[1]) : kNoHit;
	double tx = std::abs(d[0]) > kEps ? ((d[0] > 0 ? (i + 1 - fx) : (fx - i)) * dtx) : kNoHit;
	double ty = std::abs(d[1]) > kEps ? ((d[1] > 0 ? (j + 1 - fy) : (fy - j)) * dty) : kNoHit;
	double t_cell_start = 0;
	while (t_cell_start <= max_range_m)
	{
		if (i >= 0 && j >= 0 && i < m_nx && j < m_ny)
			for (uint32_t ref : m_cells[size_t(j) * m_nx + i])
			{
				const double t = primitiveHit(ref, o, d, skip_foliage);
				if (t < best)
				{
					best = t;
					best_ref = ref;
				}
			}
		const double t_exit = std::min(tx, ty);
		if (best <= t_exit || t_exit == kNoHit) break;
		t_cell_start = t_exit;
		if (tx < ty)
		{
			i += si;
			tx += dtx;
		}
		else
		{
			j += sj;
			ty += dty;
		}
		if ((i < 0 && si < 0) || (j < 0 && sj < 0) || (i >= m_nx && si > 0) || (j >= m_ny && sj > 0)) break;
	}
	std::optional<Material> transient_material;
	const double transient =
		transients ? nearestTransient(*transients, o, d, skip_foliage, transient_material) : kNoHit;
	const double ground = terrainHit(o, d, std::min({best, transient, max_range_m}));
	RayHit hit;
	if (transient < best && transient <= ground)
	{
		hit.range_m = transient;
		hit.material = transient_material;
	}
	else if (ground < best)
	{
		hit.range_m = ground;
		hit.on_road = onRoad(o[0] + ground * d[0], o[1] + ground * d[1]);
	}
	else
	{
		if (best == kNoHit) return std::nullopt;
		hit.range_m = best;
		const uint32_t kind = best_ref & (3u << 30), idx = best_ref & ~(3u << 30);
		hit.material = kind == kBox		 ? m_world.boxes[idx].material
			: kind == kCylinder ? m_world.cylinders[idx].material
								: m_world.spheres[idx].material;
	}
	if (hit.range_m > max_range_m) return std::nullopt;
	return hit;
}

}  // namespace placerec::sim
