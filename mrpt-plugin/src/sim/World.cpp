/* Multi-sensor place recognition (placerec). */
// Procedural worlds: the seed's street network, built up along both sides of
// every street (town houses or farmsteads, kerbs, props). Every number drawn
// comes from SimRandom streams of the seed, so a seed is a world. What may
// stand where is decided by the road map (nothing on a carriageway) and an
// occupancy raster (nothing inside something else), not by a grid.
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/World.h>

#include "OutsideRegion.h"
#include <placerec/sim/StreetAxis.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace placerec::sim
{
const char* materialName(Material m)
{
	switch (m)
	{
		case Material::Pavement: return "pavement";
		case Material::Kerb: return "kerb";
		case Material::Facade: return "facade";
		case Material::Roof: return "roof";
		case Material::CarBody: return "car_body";
		case Material::CarGlass: return "car_glass";
		case Material::Clothing: return "clothing";
		case Material::Pole: return "pole";
		case Material::Trunk: return "trunk";
		case Material::Foliage: return "foliage";
		case Material::Fence: return "fence";
		case Material::Sign: return "sign";
		case Material::Hay: return "hay";
	}
	return "unknown";
}

const char* groundCoverName(GroundCover c)
{
	switch (c)
	{
		case GroundCover::Meadow: return "meadow";
		case GroundCover::Pasture: return "pasture";
		case GroundCover::Wheat: return "wheat";
		case GroundCover::Ploughed: return "ploughed";
		case GroundCover::CropRows: return "crop_rows";
	}
	return "unknown";
}

const char* profileName(Profile p)
{
	switch (p)
	{
		case Profile::Urban: return "urban";
		case Profile::Rural: return "rural";
		case Profile::Lighting: return "lighting";
	}
	return "unknown";
}

Profile parseProfile(const std::string& name)
{
	if (name == "urban") return Profile::Urban;
	if (name == "rural") return Profile::Rural;
	if (name == "lighting") return Profile::Lighting;
	throw std::invalid_argument(
		"unknown profile '" + name + "' (valid: urban, rural, lighting)");
}

int fieldAt(const std::vector<Field>& fields, double x, double y)
{
	for (size_t f = 0; f < fields.size(); f++)
	{
		// Even-odd rule: a horizontal ray from the point crosses the outline
		// an odd number of times when the point is inside.
		const auto& o = fields[f].outline;
		bool inside = false;
		for (size_t i = 0, j = o.size() - 1; i < o.size(); j = i++)
			if ((o[i][1] > y) != (o[j][1] > y) &&
				x < o[j][0] + (y - o[j][1]) * (o[i][0] - o[j][0]) / (o[i][1] - o[j][1]))
				inside = !inside;
		if (inside) return int(f);
	}
	return -1;
}

void appendCar(const CarLook& look, double cx, double cy, double z, double yaw, std::vector<Box>& out)
{
	const double len = look.length_m, width = look.width_m;
	out.push_back({cx, cy, z + 0.25, len / 2, width / 2, 0.85, yaw, Material::CarBody, look.colour, -1});
	out.push_back({cx - std::cos(yaw) * 0.2, cy - std::sin(yaw) * 0.2, z + 1.1, len * 0.28, width / 2 - 0.08, 0.5, yaw,
				   Material::CarGlass, {40, 50, 60}, -1});
}

double Terrain::height(double x, double y) const
{
	double h = 0;
	for (const auto& w : waves) h += w.amplitude_m * std::sin(w.kx * x + w.ky * y + w.phase);
	return h;
}

std::array<double, 2> Terrain::gradient(double x, double y) const
{
	std::array<double, 2> g{0, 0};
	for (const auto& w : waves)
	{
		const double c = w.amplitude_m * std::cos(w.kx * x + w.ky * y + w.phase);
		g[0] += c * w.kx;
		g[1] += c * w.ky;
	}
	return g;
}

double Terrain::maxSlope() const
{
	double s = 0;
	for (const auto& w : waves) s += std::abs(w.amplitude_m) * std::hypot(w.kx, w.ky);
	return s;
}

double Terrain::maxHeight() const
{
	double s = 0;
	for (const auto& w : waves) s += std::abs(w.amplitude_m);
	return s;
}

namespace
{
/** Which square metres something already stands on. */
class Occupancy
{
   public:
	Occupancy(double x0, double y0, double x1, double y1)
		: m_x0(x0), m_y0(y0), m_nx(int(std::ceil(x1 - x0)) + 1), m_ny(int(std::ceil(y1 - y0)) + 1),
		  m_cells(size_t(m_nx) * size_t(m_ny), 0)
	{
	}
	/** Whether the rectangle (centre, half sizes, yaw), grown by `margin`,
	 * touches no cell taken. */
	bool isFree(double cx, double cy, double hx, double hy, double yaw, double margin) const
	{
		bool free = true;
		visit(cx, cy, hx, hy, yaw, margin, [&](uint8_t& cell) { free = free && !cell; });
		return free;
	}
	/** Marks the grown rectangle's cells taken, whatever stood there. */
	void take(double cx, double cy, double hx, double hy, double yaw, double margin)
	{
		visit(cx, cy, hx, hy, yaw, margin, [](uint8_t& cell) { cell = 1; });
	}

   private:
	template <typename Visit>
	void visit(double cx, double cy, double hx, double hy, double yaw, double margin, Visit&& f) const
	{
		const double c = std::cos(yaw), s = std::sin(yaw);
		hx += margin;
		hy += margin;
		for (double u = -hx; u <= hx + 1e-9; u += std::min(0.5, hx))
			for (double v = -hy; v <= hy + 1e-9; v += std::min(0.5, hy))
			{
				const int i = int(std::floor(cx + c * u - s * v - m_x0)), j = int(std::floor(cy + s * u + c * v - m_y0));
				if (i < 0 || j < 0 || i >= m_nx || j >= m_ny) continue;
				f(m_cells[size_t(j) * size_t(m_nx) + size_t(i)]);
			}
	}

   private:
	double m_x0, m_y0;
	int m_nx, m_ny;
	mutable std::vector<uint8_t> m_cells;
};

/** Builds one world; member functions are the generation steps. */
class WorldBuilder
{
   public:
	WorldBuilder(const WorldOptions& o)
		: m_opts(o),
		  m_layout(SimRandom::stream(o.seed, "world-layout")),
		  m_props(SimRandom::stream(o.seed, "world-props")),
		  m_looks(SimRandom::stream(o.seed, "world-looks"))
	{
	}

	World build()
	{
		World& w = m_world;
		w.profile = m_opts.profile;
		w.seed = m_opts.seed;
		w.route_length_m = m_opts.route_length_m;
		const bool urban = m_opts.profile == Profile::Urban;
		w.road_width_m = urban ? 12.0 : 6.0;
		w.network = generateStreetNetwork(m_opts.profile, m_opts.seed, m_opts.route_length_m);
		// Built up to this far beyond the outermost streets (urban: the
		// street fronts and three rows of outskirts behind them).
		const double margin = 70;
		const auto b = w.network.bounds();
		w.min_x = b[0] - margin;
		w.min_y = b[1] - margin;
		w.max_x = b[2] + margin;
		w.max_y = b[3] + margin;
		w.road_map = RoadMap(w.network, {w.min_x - 60, w.min_y - 60, w.max_x + 60, w.max_y + 60});
		m_taken = std::make_unique<Occupancy>(w.min_x, w.min_y, w.max_x, w.max_y);
		if (!urban) makeTerrain();
		roundaboutIsland(urban);
		if (urban)
			buildUrban();
		else
			buildRural();
		makeTwins();
		if (urban) outskirts();
		return std::move(m_world);
	}

   private:
	double ground(double x, double y) const { return m_world.terrain.height(x, y); }
	double clearance(double x, double y) const { return m_world.road_map.clearance(x, y); }

	/** Whether a rectangle (centre, half sizes, yaw) keeps `min_m` off
	 * every carriageway: its outline sampled every metre, and its centre. */
	bool offTheRoads(double cx, double cy, double hx, double hy, double yaw, double min_m) const
	{
		const double c = std::cos(yaw), s = std::sin(yaw);
		if (clearance(cx, cy) < min_m) return false;
		const double step_x = 2 * hx / std::max(1.0, std::ceil(2 * hx)), step_y = 2 * hy / std::max(1.0, std::ceil(2 * hy));
		for (double u = -hx; u <= hx + 1e-9; u += step_x)
			for (double v : {-hy, hy})
				if (clearance(cx + c * u - s * v, cy + s * u + c * v) < min_m) return false;
		for (double v = -hy; v <= hy + 1e-9; v += step_y)
			for (double u : {-hx, hx})
				if (clearance(cx + c * u - s * v, cy + s * u + c * v) < min_m) return false;
		return true;
	}

	void makeTerrain()
	{
		// Four long waves, 150-500 m, a few metres high: rolling prairie.
		for (int i = 0; i < 4; i++)
		{
			const double wavelength = m_layout.uniform(150, 500);
			const double dir = m_layout.uniform(0, M_PI);
			const double k = 2 * M_PI / wavelength;
			m_world.terrain.waves.push_back(
				{m_layout.uniform(0.4, 1.6), k * std::cos(dir), k * std::sin(dir),
				 m_layout.uniform(0, 2 * M_PI)});
		}
	}

	/** The roundabout's island: a raised kerb with a tree, kept free of
	 * everything else. */
	void roundaboutIsland(bool urban)
	{
		const StreetNetwork& n = m_world.network;
		if (n.roundabout_radius_m <= 0) return;
		const double r = n.roundabout_radius_m - 4.5;
		const auto c = n.roundabout_centre;
		m_taken->take(c[0], c[1], r, r, 0, 0);
		m_world.cylinders.push_back({c[0], c[1], 0, urban ? 0.15 : 0.1, r, Material::Kerb, {120, 140, 100}});
		addTree(c[0], c[1], 0.15, 1.0);
	}

	FacadeStyle urbanStyle()
	{
		FacadeStyle s;
		s.seed = m_looks.next();
		s.brick = m_looks.chance(0.4);
		static const Rgb brick[] = {{150, 70, 50}, {170, 95, 70}, {120, 60, 45}, {160, 120, 90}};
		static const Rgb plaster[] = {{220, 210, 190}, {200, 200, 200}, {230, 220, 170},
									  {180, 190, 200}, {210, 180, 160}, {160, 160, 150}};
		s.wall = s.brick ? brick[m_looks.integer(0, 3)] : plaster[m_looks.integer(0, 5)];
		s.floor_height_m = m_looks.uniform(2.8, 3.6);
		s.window_spacing_m = m_looks.uniform(2.2, 4.0);
		s.window_width_m = m_looks.uniform(0.8, std::min(1.8, s.window_spacing_m - 0.5));
		s.window_height_m = m_looks.uniform(1.0, s.floor_height_m - 1.0);
		s.shop_front = m_looks.chance(0.5);
		return s;
	}

	FacadeStyle ruralStyle(bool barn)
	{
		FacadeStyle s;
		s.seed = m_looks.next();
		s.planks = true;
		// Barns: wide double doors on their long walls (the shop front
		// slot of the facade).
		s.shop_front = barn;
		static const Rgb wood[] = {{150, 40, 35}, {230, 230, 220}, {120, 110, 90}, {200, 180, 120}};
		s.wall = wood[m_looks.integer(0, 3)];
		s.floor_height_m = 3.2;
		s.window_spacing_m = m_looks.uniform(4.0, 7.0);
		s.window_width_m = 1.0;
		s.window_height_m = 1.3;
		return s;
	}

	void addBuilding(double cx, double cy, double z0, double hx, double hy, double height,
					 double yaw, const FacadeStyle& style)
	{
		Box b{cx, cy, z0, hx, hy, height, yaw, Material::Facade, style.wall,
			  int(m_world.buildings.size())};
		m_world.buildings.push_back({m_world.boxes.size(), style, -1});
		m_world.boxes.push_back(b);
	}

	/** Town houses along one side of a street (`side` +1: left, -1:
	 * right), 2.5 m back from the kerb, wherever they keep clear of every
	 * other road and of each other. */
	void buildingsAlong(const Street& street, int side, double kerb)
	{
		const StreetAxis axis(street);
		const double half = street.width_m / 2, setback = 2.5;
		double t = m_layout.uniform(0, 4);
		while (t < axis.length() - 6)
		{
			const double width = std::min(m_layout.uniform(9, 24), axis.length() - t);
			const double depth = m_layout.uniform(7, 16);
			const double height = m_layout.uniform(6, 28);
			const auto c = axis.at(t + width / 2, side * (half + setback + depth / 2));
			const double yaw = axis.yaw(t + width / 2);
			if (width >= 6 && offTheRoads(c[0], c[1], width / 2, depth / 2, yaw, setback - 0.5) &&
				m_taken->isFree(c[0], c[1], width / 2, depth / 2, yaw, 0.3))
			{
				m_taken->take(c[0], c[1], width / 2, depth / 2, yaw, 0.3);
				addBuilding(c[0], c[1], kerb, width / 2, depth / 2, height, yaw, urbanStyle());
				t += width + (m_layout.chance(0.2) ? m_layout.uniform(5, 10) : m_layout.uniform(0, 1.5));
			}
			else
				t += 2;
		}
	}

	/** Sidewalk slabs 4 m wide along one side, stopping where another road
	 * begins. */
	void sidewalk(const Street& street, int side, double kerb)
	{
		const StreetAxis axis(street);
		const double half = street.width_m / 2, piece = 4;
		for (double t = 0; t < axis.length(); t += piece)
		{
			const double len = std::min(piece, axis.length() - t);
			const auto c = axis.at(t + len / 2, side * (half + 2));
			const double yaw = axis.yaw(t + len / 2);
			// The inner edge touches this road; half a metre in from it must
			// not be on another.
			if (!offTheRoads(c[0], c[1], len / 2, 1.5, yaw, 0.2)) continue;
			m_world.boxes.push_back({c[0], c[1], 0, len / 2 + 0.02, 2, kerb, yaw, Material::Kerb, {150, 148, 140}, -1});
		}
	}

	void buildUrban()
	{
		const double kerb = kTownKerbHeightM;
		for (const Street& s : m_world.network.streets)
			for (int side : {-1, 1})
			{
				sidewalk(s, side, kerb);
				buildingsAlong(s, side, kerb);
				streetProps(s, side, kerb);
			}
		parkedCars();
	}

	/** The city goes on beyond its outermost streets: town houses on lots
	 * of the ground outside the network (OutsideRegion) out to the world's
	 * bounds, at least `kBehind` m off every carriageway, so behind the
	 * street fronts, each squared to its nearest street. A view out of the
	 * city (down a dead end, out of a corner that opens outwards, through a
	 * gap between two houses) meets more city, as in a real one, instead of
	 * bare ground up to the horizon. They take a random stream of their
	 * own, so the streets' own buildings and props are those of a world
	 * without them. */
	void outskirts()
	{
		constexpr double kPitch = 20, kBehind = 10;
		World& w = m_world;
		const OutsideRegion outside(w.road_map, {w.min_x, w.min_y, w.max_x, w.max_y});
		SimRandom rng = SimRandom::stream(m_opts.seed, "world-outskirts");
		auto inside_the_outskirts = [&](double cx, double cy, double hx, double hy, double yaw)
		{
			const double c = std::cos(yaw), s = std::sin(yaw);
			for (double u : {-hx, 0.0, hx})
				for (double v : {-hy, 0.0, hy})
				{
					const double x = cx + c * u - s * v, y = cy + s * u + c * v;
					if (x < w.min_x || y < w.min_y || x > w.max_x || y > w.max_y || !outside.contains(x, y)) return false;
				}
			return true;
		};
		for (double x = w.min_x + kPitch / 2; x < w.max_x; x += kPitch)
			for (double y = w.min_y + kPitch / 2; y < w.max_y; y += kPitch)
			{
				const double cx = x + rng.uniform(-4, 4), cy = y + rng.uniform(-4, 4);
				const double width = rng.uniform(10, 20), depth = rng.uniform(8, 16), height = rng.uniform(6, 24);
				if (!outside.contains(cx, cy) || clearance(cx, cy) < kBehind) continue;
				const double yaw = nearestStreetYaw(cx, cy);
				// A lot too tight for the house takes a smaller one.
				for (double scale : {1.0, 0.6})
				{
					const double hx = scale * width / 2, hy = scale * depth / 2;
					if (!inside_the_outskirts(cx, cy, hx, hy, yaw) || !offTheRoads(cx, cy, hx, hy, yaw, kBehind) ||
						!m_taken->isFree(cx, cy, hx, hy, yaw, 1.0))
						continue;
					m_taken->take(cx, cy, hx, hy, yaw, 1.0);
					addBuilding(cx, cy, 0, hx, hy, height, yaw, urbanStyle());
					break;
				}
			}
	}

	/** The direction of the street segment nearest to (x, y), radians. */
	double nearestStreetYaw(double x, double y) const
	{
		double best = 1e300, yaw = 0;
		for (const Street& s : m_world.network.streets)
			for (size_t k = 0; k + 1 < s.points.size(); k++)
			{
				const Point2 &a = s.points[k], &b = s.points[k + 1];
				const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
				if (len2 <= 0) continue;
				const double t = std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / len2, 0.0, 1.0);
				const double ex = a[0] + t * dx - x, ey = a[1] + t * dy - y, d2 = ex * ex + ey * ey;
				if (d2 < best)
				{
					best = d2;
					yaw = std::atan2(dy, dx);
				}
			}
		return yaw;
	}

	/** Lamp posts, signs and street trees along one side's kerb. */
	void streetProps(const Street& street, int side, double kerb)
	{
		World& w = m_world;
		const StreetAxis axis(street);
		const double half = street.width_m / 2;
		const bool trees = m_props.chance(0.4);
		for (double t = m_props.uniform(3, 12); t < axis.length() - 3; t += m_props.uniform(22, 34))
		{
			const auto p = axis.at(t, side * (half + 0.5));
			const bool place = clearance(p[0], p[1]) > 0.3;
			if (place)
			{
				w.cylinders.push_back({p[0], p[1], kerb, kerb + 7.0, 0.1, Material::Pole, {80, 85, 90}});
				w.spheres.push_back({p[0], p[1], kerb + 7.0, 0.35, Material::Pole, {230, 230, 200}});
			}
			if (m_props.chance(0.3))
			{
				// A traffic sign on its own post, facing the street.
				const auto q = axis.at(t + 2, side * (half + 0.5));
				static const Rgb colours[] = {{200, 30, 30}, {30, 60, 170}, {240, 200, 20}, {30, 130, 60}};
				const Rgb colour = colours[m_props.integer(0, 3)];
				if (!place || clearance(q[0], q[1]) <= 0.3) continue;
				const double yaw = axis.yaw(t + 2);
				w.cylinders.push_back({q[0], q[1], kerb, kerb + 2.6, 0.04, Material::Pole, {150, 150, 150}});
				w.boxes.push_back({q[0] + side * std::sin(yaw) * 0.05, q[1] - side * std::cos(yaw) * 0.05, kerb + 2.0,
								   0.4, 0.03, 0.6, yaw, Material::Sign, colour, -1});
			}
		}
		if (!trees) return;
		for (double t = m_props.uniform(5, 10); t < axis.length() - 5; t += m_props.uniform(9, 15))
		{
			const auto p = axis.at(t, side * (half + 1.3));
			if (clearance(p[0], p[1]) > 1.0 && m_taken->isFree(p[0], p[1], 0.3, 0.3, 0, 0))
				addTree(p[0], p[1], kerb, 0.7);
		}
	}

	void addTree(double x, double y, double z0, double scale)
	{
		const double trunk = m_props.uniform(2.0, 3.5) * scale + 1.0;
		const double crown = m_props.uniform(1.4, 2.8) * scale + 0.6;
		const Rgb leaf{uint8_t(m_props.integer(30, 70)), uint8_t(m_props.integer(80, 120)),
					   uint8_t(m_props.integer(20, 50))};
		m_world.cylinders.push_back({x, y, z0, z0 + trunk + crown * 0.5, 0.12 + 0.05 * scale,
									 Material::Trunk, {90, 70, 50}});
		m_world.spheres.push_back({x, y, z0 + trunk + crown * 0.7, crown, Material::Foliage, leaf});
	}

	CarLook carLook()
	{
		static const Rgb colours[] = {{200, 200, 205}, {30, 30, 35},  {150, 20, 20}, {20, 50, 120},
									  {230, 230, 230}, {90, 95, 100}, {200, 170, 40}, {40, 90, 60}};
		CarLook look;
		look.colour = colours[m_props.integer(0, 7)];
		look.length_m = m_props.uniform(3.9, 4.9);
		look.width_m = m_props.uniform(1.7, 1.9);
		return look;
	}

	/** Parking spaces along both kerbs, never across a junction's mouth:
	 * the kerb beside each space must be this street's, not another road.
	 * About a third hold a car when the day begins. */
	void parkedCars()
	{
		for (const Street& s : m_world.network.streets)
		{
			if (s.one_way) continue;
			const StreetAxis axis(s);
			for (int side : {-1, 1})
			{
				const double off = side * (s.width_m / 2 - 1.1);
				for (double t = m_props.uniform(0, 6); t < axis.length(); t += m_props.uniform(5.5, 7.0))
				{
					const bool taken = m_props.chance(0.35);
					if (t < 12 || t > axis.length() - 12) continue;
					bool kerb_clear = true;
					for (double dt : {-3.0, 0.0, 3.0})
					{
						const auto k = axis.at(t + dt, side * (s.width_m / 2 + 0.6));
						kerb_clear = kerb_clear && clearance(k[0], k[1]) > 0.2;
					}
					if (!kerb_clear) continue;
					const auto c = axis.at(t, off);
					ParkingSpace space{c[0], c[1], axis.yaw(t) + (side > 0 ? M_PI : 0), std::nullopt};
					if (taken) space.first = carLook();
					m_world.parking.push_back(space);
				}
			}
		}
	}

	/** Farmland: fields between the roads, farmsteads (house, barn, silo,
	 * mailbox), hedgerows or fences along the roads, bushes, shelterbelts,
	 * trees, straw bales, power lines, and signs at junctions and along
	 * the roads. */
	void buildRural()
	{
		World& w = m_world;
		makeFields();
		for (const Street& s : w.network.streets)
			for (int side : {-1, 1}) farmsteads(s, side);
		// Scattered trees, kept off the roads.
		const int trees = int((w.max_x - w.min_x) * (w.max_y - w.min_y) / 4000);
		for (int k = 0; k < trees; k++)
		{
			const double tx = m_props.uniform(w.min_x, w.max_x), ty = m_props.uniform(w.min_y, w.max_y);
			if (clearance(tx, ty) > 5 && m_taken->isFree(tx, ty, 0.5, 0.5, 0, 1))
			{
				m_taken->take(tx, ty, 0.5, 0.5, 0, 0);
				addTree(tx, ty, ground(tx, ty), 1.2);
			}
		}
		for (const Street& s : w.network.streets)
			for (int side : {-1, 1})
			{
				// A road side is lined by a hedgerow, a fence or nothing.
				const double edge = s.width_m / 2;
				const double kind = m_props.uniform(0, 1);
				if (kind < 0.35)
					hedgerow(s, side * (edge + m_props.uniform(2.2, 3.5)));
				else if (kind < 0.7)
					fence(s, side * (edge + 2.0));
				if (m_props.chance(0.25)) powerLine(s, side * (edge + 4.0));
				if (m_props.chance(0.2)) shelterbelt(s, side * (edge + 12.0));
				bushes(s, side);
				roadSigns(s, side);
			}
		junctionSigns();
		strawBales();
	}

	/** Every block of the network is a field of its own crop. */
	void makeFields()
	{
		const StreetNetwork& n = m_world.network;
		for (const auto& cycle : n.blocks())
		{
			Field f;
			for (DirectedStreet d : cycle)
			{
				const auto line = n.polyline(d);
				f.outline.insert(f.outline.end(), line.begin(), line.end() - 1);
			}
			static const GroundCover covers[] = {GroundCover::Meadow, GroundCover::Pasture, GroundCover::Wheat,
												 GroundCover::Ploughed, GroundCover::CropRows};
			f.cover = covers[m_layout.integer(0, 4)];
			f.row_direction = m_layout.uniform(0, M_PI);
			m_world.fields.push_back(std::move(f));
		}
	}

	/** Now and then a farmstead set back from the road: a house, a barn
	 * beside it when there is room, a silo, a mailbox at the road, trees. */
	void farmsteads(const Street& s, int side)
	{
		const StreetAxis axis(s);
		for (double t = m_layout.uniform(20, 60); t < axis.length() - 40; t += m_layout.uniform(120, 250))
		{
			if (!m_layout.chance(0.5)) continue;
			const double back = s.width_m / 2 + m_layout.uniform(15, 30);
			const double yaw = axis.yaw(t) + m_layout.uniform(-0.2, 0.2);
			const auto house = axis.at(t, side * back);
			const auto barn = axis.at(t + 22, side * (back + m_layout.uniform(-6, 6)));
			const auto silo = axis.at(t + 38, side * (back + m_layout.uniform(-2, 6)));
			const double silo_r = m_layout.uniform(2.2, 3.2), silo_h = m_layout.uniform(9, 14);
			if (!offTheRoads(house[0], house[1], 5, 4, yaw, 6) || !m_taken->isFree(house[0], house[1], 5, 4, yaw, 2))
				continue;
			m_taken->take(house[0], house[1], 5, 4, yaw, 2);
			addBuilding(house[0], house[1], ground(house[0], house[1]) - 0.3, 5, 4, 6.5, yaw, ruralStyle(false));
			// The barn is checked against the house just taken: a farmstead
			// whose barn would stand on its house has none.
			if (offTheRoads(barn[0], barn[1], 10, 6, yaw, 6) && m_taken->isFree(barn[0], barn[1], 10, 6, yaw, 2))
			{
				m_taken->take(barn[0], barn[1], 10, 6, yaw, 2);
				addBuilding(barn[0], barn[1], ground(barn[0], barn[1]) - 0.3, 10, 6, 9, yaw, ruralStyle(true));
				if (offTheRoads(silo[0], silo[1], silo_r, silo_r, 0, 6) &&
					m_taken->isFree(silo[0], silo[1], silo_r, silo_r, 0, 1))
				{
					m_taken->take(silo[0], silo[1], silo_r, silo_r, 0, 1);
					const double g = ground(silo[0], silo[1]) - 0.2;
					const uint8_t grey = uint8_t(m_looks.integer(150, 200));
					m_world.cylinders.push_back({silo[0], silo[1], g, g + silo_h, silo_r, Material::Facade, {grey, grey, uint8_t(grey + 10)}});
					m_world.spheres.push_back({silo[0], silo[1], g + silo_h, silo_r * 0.98, Material::Roof, {110, 115, 120}});
				}
			}
			// The mailbox on its post by the road, opposite the house.
			const auto mail = axis.at(t, side * (s.width_m / 2 + 1.2));
			if (clearance(mail[0], mail[1]) > 0.8)
			{
				const double g = ground(mail[0], mail[1]);
				static const Rgb colours[] = {{60, 60, 65}, {170, 30, 30}, {40, 80, 160}, {220, 220, 215}};
				m_world.cylinders.push_back({mail[0], mail[1], g, g + 1.0, 0.05, Material::Pole, {110, 90, 70}});
				m_world.boxes.push_back({mail[0], mail[1], g + 1.0, 0.25, 0.15, 0.25, axis.yaw(t), Material::Sign,
										 colours[m_props.integer(0, 3)], -1});
			}
			for (int k = 0; k < 5; k++)
			{
				const auto p = axis.at(t + m_props.uniform(-15, 35), side * (back + m_props.uniform(8, 18)));
				if (clearance(p[0], p[1]) > 4 && m_taken->isFree(p[0], p[1], 0.5, 0.5, 0, 0.5))
				{
					m_taken->take(p[0], p[1], 0.5, 0.5, 0, 0);
					addTree(p[0], p[1], ground(p[0], p[1]), 1.3);
				}
			}
		}
	}

	/** A hedgerow: overlapping clumps of leaves 1.2-2.4 m high along the
	 * road, with gaps at gates and wherever another road comes too close.
	 * The lidar sees into and through it (Material::Foliage). */
	void hedgerow(const Street& s, double off)
	{
		const StreetAxis axis(s);
		const double keep = std::abs(off) - s.width_m / 2 - 0.8;
		const Rgb base{uint8_t(m_props.integer(35, 60)), uint8_t(m_props.integer(75, 105)), uint8_t(m_props.integer(25, 45))};
		for (double t = m_props.uniform(0, 4); t < axis.length(); t += m_props.uniform(0.9, 1.5))
		{
			if (m_props.chance(0.02))
			{
				t += m_props.uniform(3, 6);	 // a gate into the field
				continue;
			}
			const auto p = axis.at(t, off + m_props.uniform(-0.3, 0.3));
			if (clearance(p[0], p[1]) < keep || !m_taken->isFree(p[0], p[1], 0.3, 0.3, 0, 0)) continue;
			const double r = m_props.uniform(0.6, 1.0);
			const double tint = m_props.uniform(0.75, 1.2);
			const Rgb leaf{uint8_t(std::min(255.0, base[0] * tint)), uint8_t(std::min(255.0, base[1] * tint)),
						   uint8_t(std::min(255.0, base[2] * tint))};
			m_world.spheres.push_back({p[0], p[1], ground(p[0], p[1]) + r * m_props.uniform(0.7, 1.4), r, Material::Foliage, leaf});
		}
	}

	/** A few bushes of one to three clumps between the road and the
	 * fields. */
	void bushes(const Street& s, int side)
	{
		const StreetAxis axis(s);
		for (double t = m_props.uniform(5, 40); t < axis.length() - 5; t += m_props.uniform(25, 70))
		{
			const auto c = axis.at(t, side * (s.width_m / 2 + m_props.uniform(3, 9)));
			if (clearance(c[0], c[1]) < 2.5 || !m_taken->isFree(c[0], c[1], 1.0, 1.0, 0, 0.5)) continue;
			m_taken->take(c[0], c[1], 1.0, 1.0, 0, 0);
			const int clumps = m_props.integer(1, 3);
			for (int k = 0; k < clumps; k++)
			{
				const double r = m_props.uniform(0.45, 0.9);
				const double x = c[0] + m_props.uniform(-0.7, 0.7), y = c[1] + m_props.uniform(-0.7, 0.7);
				const Rgb leaf{uint8_t(m_props.integer(40, 90)), uint8_t(m_props.integer(80, 125)), uint8_t(m_props.integer(20, 55))};
				m_world.spheres.push_back({x, y, ground(x, y) + r * 0.8, r, Material::Foliage, leaf});
			}
		}
	}

	/** Signs along the road now and then: a plate on a post, facing the
	 * traffic of its side. */
	void roadSigns(const Street& s, int side)
	{
		const StreetAxis axis(s);
		for (double t = m_props.uniform(20, 120); t < axis.length() - 15; t += m_props.uniform(150, 320))
		{
			const auto q = axis.at(t, side * (s.width_m / 2 + 0.9));
			if (clearance(q[0], q[1]) < 0.6) continue;
			addSignPost(q[0], q[1], axis.yaw(t), side);
		}
	}

	/** A signpost at a corner of every junction of three or more roads. */
	void junctionSigns()
	{
		const StreetNetwork& n = m_world.network;
		const auto degree = n.degrees();
		const auto out = n.outgoing();
		for (size_t j = 0; j < n.nodes.size(); j++)
		{
			if (degree[j] < 3 || out[j].empty()) continue;
			const DirectedStreet d = out[j][size_t(m_props.integer(0, int(out[j].size()) - 1))];
			const auto line = n.polyline(d);
			const Street& s = n.streets[size_t(streetOf(d))];
			const double yaw = std::atan2(line[1][1] - line[0][1], line[1][0] - line[0][0]);
			// Beside the arm, 9 m out of the junction, on its right.
			const double x = line[0][0] + 9 * std::cos(yaw) + (s.width_m / 2 + 1.0) * std::sin(yaw);
			const double y = line[0][1] + 9 * std::sin(yaw) - (s.width_m / 2 + 1.0) * std::cos(yaw);
			if (clearance(x, y) < 0.6) continue;
			addSignPost(x, y, yaw, -1);
			// A second plate below the first, pointing along another arm.
			const double g = ground(x, y);
			m_world.boxes.push_back({x, y, g + 1.5, 0.55, 0.03, 0.22, yaw + M_PI / 2, Material::Sign, {235, 235, 230}, -1});
		}
	}

	void addSignPost(double x, double y, double yaw, int side)
	{
		static const Rgb colours[] = {{200, 30, 30}, {30, 60, 170}, {240, 200, 20}, {30, 130, 60}, {235, 235, 230}};
		const Rgb colour = colours[m_props.integer(0, 4)];
		const double g = ground(x, y);
		const double top = m_props.uniform(2.0, 2.6);
		m_world.cylinders.push_back({x, y, g, g + top, 0.04, Material::Pole, {150, 150, 150}});
		m_world.boxes.push_back({x + side * std::sin(yaw) * 0.05, y - side * std::cos(yaw) * 0.05, g + top - 0.6,
								 m_props.uniform(0.3, 0.5), 0.03, m_props.uniform(0.4, 0.7), yaw, Material::Sign, colour, -1});
	}

	/** Rows of round straw bales on some of the wheat fields and pastures. */
	void strawBales()
	{
		World& w = m_world;
		for (const Field& f : w.fields)
		{
			if (f.cover != GroundCover::Wheat && f.cover != GroundCover::Pasture) continue;
			if (!m_props.chance(0.5)) continue;
			// A point well inside: the outline's vertex mean, if inside.
			double cx = 0, cy = 0;
			for (const auto& p : f.outline) cx += p[0] / double(f.outline.size()), cy += p[1] / double(f.outline.size());
			const double dx = std::cos(f.row_direction), dy = std::sin(f.row_direction);
			const int count = m_props.integer(4, 12);
			const double start = m_props.uniform(-40, 0), across = m_props.uniform(-30, 30);
			for (int k = 0; k < count; k++)
			{
				const double along = start + k * m_props.uniform(4, 9);
				const double x = cx + dx * along - dy * across, y = cy + dy * along + dx * across;
				if (clearance(x, y) < 6 || !m_taken->isFree(x, y, 0.8, 0.8, 0, 0.3)) continue;
				if (fieldAt(w.fields, x, y) != int(&f - w.fields.data())) continue;
				m_taken->take(x, y, 0.8, 0.8, 0, 0);
				const double g = ground(x, y);
				const uint8_t straw = uint8_t(m_props.integer(170, 215));
				w.cylinders.push_back({x, y, g, g + 1.25, 0.75, Material::Hay, {straw, uint8_t(straw * 0.82), uint8_t(straw * 0.45)}});
			}
		}
	}

	/** Posts every 3 m and a rail between neighbours, broken where another
	 * road comes too close. */
	void fence(const Street& s, double off)
	{
		const StreetAxis axis(s);
		const double spacing = 3.0, keep = std::abs(off) - s.width_m / 2 - 0.5;
		bool previous = false;
		Point2 last{0, 0};
		for (double t = 0; t < axis.length(); t += spacing)
		{
			const auto p = axis.at(t, off);
			const bool ok = clearance(p[0], p[1]) > keep;
			if (!ok)
			{
				previous = false;
				continue;
			}
			const double g = ground(p[0], p[1]);
			m_world.cylinders.push_back({p[0], p[1], g, g + 1.2, 0.06, Material::Fence, {120, 100, 80}});
			if (previous)
			{
				const double mx = (p[0] + last[0]) / 2, my = (p[1] + last[1]) / 2;
				const double len = std::hypot(p[0] - last[0], p[1] - last[1]);
				m_world.boxes.push_back({mx, my, ground(mx, my) + 1.0, len / 2, 0.03, 0.1,
										 std::atan2(p[1] - last[1], p[0] - last[0]), Material::Fence, {130, 110, 85}, -1});
			}
			previous = true;
			last = p;
		}
	}

	void powerLine(const Street& s, double off)
	{
		const StreetAxis axis(s);
		for (double t = m_props.uniform(5, 40); t < axis.length(); t += m_props.uniform(45, 60))
		{
			const auto p = axis.at(t, off);
			if (clearance(p[0], p[1]) < std::abs(off) - s.width_m / 2 - 0.5) continue;
			const double g = ground(p[0], p[1]);
			m_world.cylinders.push_back({p[0], p[1], g, g + 9.0, 0.14, Material::Pole, {100, 80, 60}});
			m_world.boxes.push_back({p[0], p[1], g + 8.2, 0.08, 1.1, 0.12, axis.yaw(t), Material::Pole, {100, 80, 60}, -1});
		}
	}

	void shelterbelt(const Street& s, double off)
	{
		const StreetAxis axis(s);
		const double start = m_props.uniform(0, axis.length() * 0.7);
		const double length = m_props.uniform(40, 120);
		for (double t = start; t < std::min(axis.length(), start + length); t += m_props.uniform(5, 8))
		{
			const auto p = axis.at(t, off);
			if (clearance(p[0], p[1]) < std::abs(off) - s.width_m / 2 - 1 ||
				!m_taken->isFree(p[0], p[1], 0.5, 0.5, 0, 0.5))
				continue;
			m_taken->take(p[0], p[1], 0.5, 0.5, 0, 0);
			addTree(p[0], p[1], ground(p[0], p[1]), 1.5);
		}
	}

	/** One building in ten takes the facade and height of another, so that
	 * distinct places look alike (a trap for appearance-only matching). */
	void makeTwins()
	{
		auto& bs = m_world.buildings;
		if (bs.size() < 4) return;
		// A building copied from keeps its own look: no chains of copies.
		std::vector<bool> copied_from(bs.size(), false);
		for (size_t i = 0; i < bs.size(); i++)
		{
			if (!m_looks.chance(0.1)) continue;
			const size_t src = size_t(m_looks.integer(0, int(bs.size()) - 1));
			if (src == i || bs[src].twin_of >= 0 || copied_from[i]) continue;
			copied_from[src] = true;
			bs[i].style = bs[src].style;
			bs[i].twin_of = int(src);
			m_world.boxes[bs[i].box].height = m_world.boxes[bs[src].box].height;
			m_world.boxes[bs[i].box].colour = m_world.boxes[bs[src].box].colour;
		}
	}

	WorldOptions m_opts;
	SimRandom m_layout, m_props, m_looks;
	World m_world;
	std::unique_ptr<Occupancy> m_taken;
};
}  // namespace

World generateWorld(const WorldOptions& options) { return WorldBuilder(options).build(); }

}  // namespace placerec::sim
