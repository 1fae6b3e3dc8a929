/* Multi-sensor place recognition (placerec). */
// Procedural worlds: the urban street grid and the rural road grid. Every
// number drawn comes from SimRandom streams of the seed, so a seed is a world.
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/World.h>

#include <algorithm>
#include <cmath>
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

double minimumBlockSize(Profile p) { return p == Profile::Urban ? 40.0 : 100.0; }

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
/** A road's axis: where a distance along it, and an offset to its left,
 * put a thing beside the road. */
struct RoadAxis
{
	explicit RoadAxis(const RoadSegment& s)
		: x0(s.x0), y0(s.y0), length(std::hypot(s.x1 - s.x0, s.y1 - s.y0)),
		  dx((s.x1 - s.x0) / length), dy((s.y1 - s.y0) / length)
	{
	}
	double x(double t, double left) const { return x0 + dx * t - dy * left; }
	double y(double t, double left) const { return y0 + dy * t + dx * left; }
	double yaw() const { return std::atan2(dy, dx); }

	double x0, y0, length, dx, dy;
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
		const bool urban = m_opts.profile == Profile::Urban;
		// The route (Route.cpp) drives 34 block sides in the urban and rural
		// profiles and one 8-side loop in the lighting profile.
		const double sides = m_opts.profile == Profile::Lighting ? 8.0 : 34.0;
		w.block_m = std::max(minimumBlockSize(m_opts.profile), m_opts.route_length_m / sides);
		w.road_width_m = urban ? 12.0 : 6.0;
		w.min_x = -w.block_m;
		w.min_y = -w.block_m;
		w.max_x = (w.blocks_x + 1) * w.block_m;
		w.max_y = (w.blocks_y + 1) * w.block_m;
		if (!urban) makeTerrain();
		makeRoads();
		if (urban)
			buildUrban();
		else
			buildRural();
		makeTwins();
		return w;
	}

   private:
	double ground(double x, double y) const { return m_world.terrain.height(x, y); }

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

	void makeRoads()
	{
		World& w = m_world;
		const bool gravel = m_opts.profile != Profile::Urban;
		for (int j = 0; j <= w.blocks_y; j++)
			w.roads.push_back({w.min_x, j * w.block_m, w.max_x, j * w.block_m, w.road_width_m, gravel});
		for (int i = 0; i <= w.blocks_x; i++)
			w.roads.push_back({i * w.block_m, w.min_y, i * w.block_m, w.max_y, w.road_width_m, gravel});
	}

	/** Block (i, j)'s footprint inside the roads around it. */
	void footprint(int i, int j, double& x0, double& y0, double& x1, double& y1) const
	{
		const double h = m_world.road_width_m / 2;
		x0 = i * m_world.block_m + h;
		x1 = (i + 1) * m_world.block_m - h;
		y0 = j * m_world.block_m + h;
		y1 = (j + 1) * m_world.block_m - h;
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

	/** Buildings along one side of a block, from p0 towards p1, inward
	 * normal n (unit), on a sidewalk of height `kerb`. */
	void buildSide(double p0x, double p0y, double p1x, double p1y, double nx, double ny,
				   double kerb, double corner)
	{
		const double len = std::hypot(p1x - p0x, p1y - p0y);
		const double dx = (p1x - p0x) / len, dy = (p1y - p0y) / len;
		const double yaw = std::atan2(dy, dx);
		const double setback = 2.5;
		double t = corner;
		while (t < len - corner - 6)
		{
			const double width = std::min(m_layout.uniform(9, 24), len - corner - t);
			if (width < 6) break;
			const double depth = m_layout.uniform(7, corner - setback - 0.5);
			const double height = m_layout.uniform(6, 28);
			const double mid = t + width / 2;
			addBuilding(
				p0x + dx * mid + nx * (setback + depth / 2), p0y + dy * mid + ny * (setback + depth / 2),
				kerb, width / 2, depth / 2, height, yaw, urbanStyle());
			t += width + (m_layout.chance(0.2) ? m_layout.uniform(5, 10) : m_layout.uniform(0, 1.5));
		}
	}

	void buildUrban()
	{
		World& w = m_world;
		const double kerb = 0.15;
		const double corner = std::min(14.0, (w.block_m - w.road_width_m) / 2 - 1);
		for (int i = -1; i <= w.blocks_x; i++)
			for (int j = -1; j <= w.blocks_y; j++)
			{
				double x0, y0, x1, y1;
				footprint(i, j, x0, y0, x1, y1);
				w.boxes.push_back({(x0 + x1) / 2, (y0 + y1) / 2, 0, (x1 - x0) / 2, (y1 - y0) / 2, kerb,
								   0, Material::Kerb, {150, 148, 140}, -1});
				buildSide(x0, y0, x1, y0, 0, 1, kerb, corner);	// south side
				buildSide(x1, y0, x1, y1, -1, 0, kerb, corner);	// east
				buildSide(x1, y1, x0, y1, 0, -1, kerb, corner);	// north
				buildSide(x0, y1, x0, y0, 1, 0, kerb, corner);	// west
				// Corner buildings fill some of the corners the sides leave.
				const double cs = corner - 2.5;
				const double cxs[] = {x0 + 2.5 + cs / 2, x1 - 2.5 - cs / 2};
				const double cys[] = {y0 + 2.5 + cs / 2, y1 - 2.5 - cs / 2};
				for (double cx : cxs)
					for (double cy : cys)
						if (cs > 5 && m_layout.chance(0.5))
							addBuilding(cx, cy, kerb, cs / 2, cs / 2, m_layout.uniform(8, 30), 0, urbanStyle());
				streetProps(x0, y0, x1, y1, kerb);
			}
		parkedCars();
	}

	/** Lamp posts, signs and street trees along a block's kerbs. */
	void streetProps(double x0, double y0, double x1, double y1, double kerb)
	{
		World& w = m_world;
		struct Side
		{
			double ax, ay, bx, by, nx, ny;
		};
		const Side sides[] = {{x0, y0, x1, y0, 0, 1}, {x1, y0, x1, y1, -1, 0},
							  {x1, y1, x0, y1, 0, -1}, {x0, y1, x0, y0, 1, 0}};
		for (const Side& s : sides)
		{
			const double len = std::hypot(s.bx - s.ax, s.by - s.ay);
			const double dx = (s.bx - s.ax) / len, dy = (s.by - s.ay) / len;
			const bool trees = m_props.chance(0.4);
			for (double t = m_props.uniform(3, 12); t < len - 3; t += m_props.uniform(22, 34))
			{
				const double px = s.ax + dx * t + s.nx * 0.5, py = s.ay + dy * t + s.ny * 0.5;
				w.cylinders.push_back({px, py, kerb, kerb + 7.0, 0.1, Material::Pole, {80, 85, 90}});
				w.spheres.push_back({px, py, kerb + 7.0, 0.35, Material::Pole, {230, 230, 200}});
				if (m_props.chance(0.3))
				{
					// A traffic sign on its own post, facing the street.
					const double sx = px + dx * 2, sy = py + dy * 2;
					w.cylinders.push_back({sx, sy, kerb, kerb + 2.6, 0.04, Material::Pole, {150, 150, 150}});
					static const Rgb colours[] = {{200, 30, 30}, {30, 60, 170}, {240, 200, 20}, {30, 130, 60}};
					w.boxes.push_back({sx - s.nx * 0.05, sy - s.ny * 0.05, kerb + 2.0, 0.4, 0.03, 0.6,
									   std::atan2(dy, dx), Material::Sign, colours[m_props.integer(0, 3)], -1});
				}
			}
			if (!trees) continue;
			for (double t = m_props.uniform(5, 10); t < len - 5; t += m_props.uniform(9, 15))
				addTree(s.ax + dx * t + s.nx * 1.3, s.ay + dy * t + s.ny * 1.3, kerb, 0.7);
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

	/** Whether `t` metres along road `s` lies within `clearance` of an
	 * intersection (roads start at the world's edge, a block before the
	 * first intersection). */
	bool nearIntersection(const RoadSegment& s, double t, double clearance) const
	{
		const double along = std::fmod(t + (s.x0 + s.y0 - m_world.min_x - m_world.min_y), m_world.block_m);
		return along < clearance || along > m_world.block_m - clearance;
	}

	void parkedCars()
	{
		for (const RoadSegment& s : m_world.roads)
		{
			const RoadAxis axis(s);
			for (int side : {-1, 1})
			{
				const double off = side * (s.width_m / 2 - 1.1);
				for (double t = m_props.uniform(0, 6); t < axis.length; t += m_props.uniform(5.5, 7.0))
				{
					if (nearIntersection(s, t, 12)) continue;
					if (!m_props.chance(0.35)) continue;
					addCar(axis.x(t, off), axis.y(t, off), axis.yaw());
				}
			}
		}
	}

	void buildRural()
	{
		World& w = m_world;
		// Farmsteads: a house and a barn, in one block of three.
		for (int i = -1; i <= w.blocks_x; i++)
			for (int j = -1; j <= w.blocks_y; j++)
			{
				double x0, y0, x1, y1;
				footprint(i, j, x0, y0, x1, y1);
				if (m_layout.chance(0.35))
				{
					const double cx = m_layout.uniform(x0 + 20, x1 - 40);
					const double cy = m_layout.chance(0.5) ? y0 + m_layout.uniform(15, 30)
														   : y1 - m_layout.uniform(15, 30);
					const double yaw = m_layout.uniform(-0.2, 0.2);
					addBuilding(cx, cy, ground(cx, cy) - 0.3, 5, 4, 6.5, yaw, ruralStyle());
					const double bx = cx + 22, by = cy + m_layout.uniform(-6, 6);
					addBuilding(bx, by, ground(bx, by) - 0.3, 10, 6, 9, yaw, ruralStyle());
					for (int k = 0; k < 5; k++)
					{
						const double tx = cx + m_props.uniform(-15, 35), ty = cy + m_props.uniform(8, 18);
						addTree(tx, ty, ground(tx, ty), 1.3);
					}
				}
				// Scattered trees, kept off the roads.
				const int trees = int((x1 - x0) * (y1 - y0) / 4000);
				for (int k = 0; k < trees; k++)
				{
					const double tx = m_props.uniform(x0 + 5, x1 - 5), ty = m_props.uniform(y0 + 5, y1 - 5);
					addTree(tx, ty, ground(tx, ty), 1.2);
				}
			}
		for (const RoadSegment& s : w.roads)
			for (int side : {-1, 1})
			{
				if (m_props.chance(0.4)) fence(s, side * (s.width_m / 2 + 2.0));
				if (m_props.chance(0.25)) powerLine(s, side * (s.width_m / 2 + 4.0));
				if (m_props.chance(0.2)) shelterbelt(s, side * (s.width_m / 2 + 12.0));
			}
	}

	void fence(const RoadSegment& s, double off)
	{
		const RoadAxis axis(s);
		const double spacing = 3.0;
		for (double t = 0; t + spacing < axis.length; t += spacing)
		{
			if (nearIntersection(s, t, 8)) continue;
			const double px = axis.x(t, off), py = axis.y(t, off);
			const double g = ground(px, py);
			m_world.cylinders.push_back({px, py, g, g + 1.2, 0.06, Material::Fence, {120, 100, 80}});
			const double mx = px + axis.dx * spacing / 2, my = py + axis.dy * spacing / 2;
			m_world.boxes.push_back({mx, my, ground(mx, my) + 1.0, spacing / 2, 0.03, 0.1, axis.yaw(),
									 Material::Fence, {130, 110, 85}, -1});
		}
	}

	void powerLine(const RoadSegment& s, double off)
	{
		const RoadAxis axis(s);
		for (double t = m_props.uniform(5, 40); t < axis.length; t += m_props.uniform(45, 60))
		{
			const double px = axis.x(t, off), py = axis.y(t, off);
			const double g = ground(px, py);
			m_world.cylinders.push_back({px, py, g, g + 9.0, 0.14, Material::Pole, {100, 80, 60}});
			m_world.boxes.push_back({px, py, g + 8.2, 0.08, 1.1, 0.12, axis.yaw(), Material::Pole, {100, 80, 60}, -1});
		}
	}

	void shelterbelt(const RoadSegment& s, double off)
	{
		const RoadAxis axis(s);
		const double start = m_props.uniform(0, axis.length * 0.7);
		const double length = m_props.uniform(40, 120);
		for (double t = start; t < std::min(axis.length, start + length); t += m_props.uniform(5, 8))
		{
			const double px = axis.x(t, off), py = axis.y(t, off);
			if (nearIntersection(s, t, 15)) continue;
			addTree(px, py, ground(px, py), 1.5);
		}
	}

	/** One building in ten takes the facade and height of another, so that
	 * distinct places look alike (a trap for appearance-only matching). */
	void makeTwins()
	{
		auto& bs = m_world.buildings;
		if (bs.size() < 4) return;
		for (size_t i = 0; i < bs.size(); i++)
		{
			if (!m_looks.chance(0.1)) continue;
			const size_t src = size_t(m_looks.integer(0, int(bs.size()) - 1));
			if (src == i || bs[src].twin_of >= 0) continue;
			bs[i].style = bs[src].style;
			bs[i].twin_of = int(src);
			m_world.boxes[bs[i].box].height = m_world.boxes[bs[src].box].height;
			m_world.boxes[bs[i].box].colour = m_world.boxes[bs[src].box].colour;
		}
	}

	WorldOptions m_opts;
	SimRandom m_layout, m_props, m_looks;
	World m_world;
};
}  // namespace

World generateWorld(const WorldOptions& options) { return WorldBuilder(options).build(); }

}  // namespace placerec::sim
