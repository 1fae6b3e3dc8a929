/* Multi-sensor place recognition (placerec). */
// Procedural worlds: the seed's street network, built up along both sides of
// every street (town houses or farmsteads, kerbs, props). Every number drawn
// comes from SimRandom streams of the seed, so a seed is a world. What may
// stand where is decided by the road map (nothing on a carriageway) and an
// occupancy raster (nothing inside something else), not by a grid.
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/World.h>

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
		case Material::Pole: return "pole";
		case Material::Trunk: return "trunk";
		case Material::Foliage: return "foliage";
		case Material::Fence: return "fence";
		case Material::Sign: return "sign";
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
/** A street's centre line by arc length: where a distance along it, and an
 * offset to its left, put a thing beside the road, and which way it faces. */
class StreetAxis
{
   public:
	explicit StreetAxis(const Street& s) : m_points(s.points), m_cumulative{0}
	{
		for (size_t k = 1; k < m_points.size(); k++)
			m_cumulative.push_back(m_cumulative.back() + std::hypot(m_points[k][0] - m_points[k - 1][0],
																	  m_points[k][1] - m_points[k - 1][1]));
	}
	double length() const { return m_cumulative.back(); }
	Point2 at(double t, double left) const
	{
		const size_t k = piece(t);
		const double seg = m_cumulative[k + 1] - m_cumulative[k];
		const double f = seg > 0 ? (t - m_cumulative[k]) / seg : 0;
		const double dx = (m_points[k + 1][0] - m_points[k][0]) / seg, dy = (m_points[k + 1][1] - m_points[k][1]) / seg;
		return {m_points[k][0] + f * (m_points[k + 1][0] - m_points[k][0]) - dy * left,
				m_points[k][1] + f * (m_points[k + 1][1] - m_points[k][1]) + dx * left};
	}
	double yaw(double t) const
	{
		const size_t k = piece(t);
		return std::atan2(m_points[k + 1][1] - m_points[k][1], m_points[k + 1][0] - m_points[k][0]);
	}

   private:
	size_t piece(double t) const
	{
		const size_t k = size_t(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), t) - m_cumulative.begin());
		return std::clamp<size_t>(k, 1, m_points.size() - 1) - 1;
	}
	std::vector<Point2> m_points;
	std::vector<double> m_cumulative;
};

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
	 * is free; marks it taken when `take`. */
	bool rectangle(double cx, double cy, double hx, double hy, double yaw, double margin, bool take)
	{
		const double c = std::cos(yaw), s = std::sin(yaw);
		hx += margin;
		hy += margin;
		for (int pass = 0; pass < (take ? 2 : 1); pass++)
			for (double u = -hx; u <= hx + 1e-9; u += std::min(0.5, hx))
				for (double v = -hy; v <= hy + 1e-9; v += std::min(0.5, hy))
				{
					const int i = int(std::floor(cx + c * u - s * v - m_x0)), j = int(std::floor(cy + s * u + c * v - m_y0));
					if (i < 0 || j < 0 || i >= m_nx || j >= m_ny) continue;
					uint8_t& cell = m_cells[size_t(j) * size_t(m_nx) + size_t(i)];
					if (pass == 0 && cell) return false;
					if (pass == 1) cell = 1;
				}
		return true;
	}

   private:
	double m_x0, m_y0;
	int m_nx, m_ny;
	std::vector<uint8_t> m_cells;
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
		// Built up to this far beyond the outermost streets.
		const double margin = urban ? 45 : 70;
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
		m_taken->rectangle(c[0], c[1], r, r, 0, 0, true);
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

	FacadeStyle ruralStyle()
	{
		FacadeStyle s;
		s.seed = m_looks.next();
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
				m_taken->rectangle(c[0], c[1], width / 2, depth / 2, yaw, 0.3, false))
			{
				m_taken->rectangle(c[0], c[1], width / 2, depth / 2, yaw, 0.3, true);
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
		const double kerb = 0.15;
		for (const Street& s : m_world.network.streets)
			for (int side : {-1, 1})
			{
				sidewalk(s, side, kerb);
				buildingsAlong(s, side, kerb);
				streetProps(s, side, kerb);
			}
		parkedCars();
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
			if (clearance(p[0], p[1]) > 1.0 && m_taken->rectangle(p[0], p[1], 0.3, 0.3, 0, 0, false))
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

	void addCar(double cx, double cy, double yaw)
	{
		static const Rgb colours[] = {{200, 200, 205}, {30, 30, 35},  {150, 20, 20}, {20, 50, 120},
									  {230, 230, 230}, {90, 95, 100}, {200, 170, 40}, {40, 90, 60}};
		const Rgb c = colours[m_props.integer(0, 7)];
		const double len = m_props.uniform(3.9, 4.9), width = m_props.uniform(1.7, 1.9);
		m_world.boxes.push_back({cx, cy, 0.25, len / 2, width / 2, 0.85, yaw, Material::CarBody, c, -1});
		m_world.boxes.push_back({cx - std::cos(yaw) * 0.2, cy - std::sin(yaw) * 0.2, 1.1, len * 0.28,
								 width / 2 - 0.08, 0.5, yaw, Material::CarGlass, {40, 50, 60}, -1});
	}

	/** Parked cars along both kerbs, never across a junction's mouth:
	 * the kerb beside each car must be this street's, not another road. */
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
					if (!m_props.chance(0.35)) continue;
					if (t < 12 || t > axis.length() - 12) continue;
					bool kerb_clear = true;
					for (double dt : {-3.0, 0.0, 3.0})
					{
						const auto k = axis.at(t + dt, side * (s.width_m / 2 + 0.6));
						kerb_clear = kerb_clear && clearance(k[0], k[1]) > 0.2;
					}
					if (!kerb_clear) continue;
					const auto c = axis.at(t, off);
					addCar(c[0], c[1], axis.yaw(t) + (side > 0 ? M_PI : 0));
				}
			}
		}
	}

	void buildRural()
	{
		World& w = m_world;
		// Farmsteads: a house and a barn set back from a road, trees by them.
		for (const Street& s : w.network.streets)
			for (int side : {-1, 1})
			{
				const StreetAxis axis(s);
				for (double t = m_layout.uniform(20, 60); t < axis.length() - 40; t += m_layout.uniform(120, 250))
				{
					if (!m_layout.chance(0.5)) continue;
					const double back = s.width_m / 2 + m_layout.uniform(15, 30);
					const double yaw = axis.yaw(t) + m_layout.uniform(-0.2, 0.2);
					const auto house = axis.at(t, side * back);
					const auto barn = axis.at(t + 22, side * (back + m_layout.uniform(-6, 6)));
					if (!offTheRoads(house[0], house[1], 5, 4, yaw, 6) || !offTheRoads(barn[0], barn[1], 10, 6, yaw, 6) ||
						!m_taken->rectangle(house[0], house[1], 5, 4, yaw, 2, false) ||
						!m_taken->rectangle(barn[0], barn[1], 10, 6, yaw, 2, false))
						continue;
					m_taken->rectangle(house[0], house[1], 5, 4, yaw, 2, true);
					m_taken->rectangle(barn[0], barn[1], 10, 6, yaw, 2, true);
					addBuilding(house[0], house[1], ground(house[0], house[1]) - 0.3, 5, 4, 6.5, yaw, ruralStyle());
					addBuilding(barn[0], barn[1], ground(barn[0], barn[1]) - 0.3, 10, 6, 9, yaw, ruralStyle());
					for (int k = 0; k < 5; k++)
					{
						const auto p = axis.at(t + m_props.uniform(-15, 35), side * (back + m_props.uniform(8, 18)));
						if (clearance(p[0], p[1]) > 4 && m_taken->rectangle(p[0], p[1], 0.5, 0.5, 0, 0.5, false))
							addTree(p[0], p[1], ground(p[0], p[1]), 1.3);
					}
				}
			}
		// Scattered trees, kept off the roads.
		const int trees = int((w.max_x - w.min_x) * (w.max_y - w.min_y) / 4000);
		for (int k = 0; k < trees; k++)
		{
			const double tx = m_props.uniform(w.min_x, w.max_x), ty = m_props.uniform(w.min_y, w.max_y);
			if (clearance(tx, ty) > 5 && m_taken->rectangle(tx, ty, 0.5, 0.5, 0, 1, false))
				addTree(tx, ty, ground(tx, ty), 1.2);
		}
		for (const Street& s : w.network.streets)
			for (int side : {-1, 1})
			{
				if (m_props.chance(0.4)) fence(s, side * (s.width_m / 2 + 2.0));
				if (m_props.chance(0.25)) powerLine(s, side * (s.width_m / 2 + 4.0));
				if (m_props.chance(0.2)) shelterbelt(s, side * (s.width_m / 2 + 12.0));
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
				!m_taken->rectangle(p[0], p[1], 0.5, 0.5, 0, 0.5, false))
				continue;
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
