/* Multi-sensor place recognition (placerec). */
// Things that come and go: parked cars, traffic, pedestrians. A place seen
// twice is not seen the same: the second visit finds other cars in the
// spaces, and passing vehicles and people hide part of what the first saw.
#include <placerec/sim/Route.h>
#include <placerec/sim/SceneChanges.h>
#include <placerec/sim/SimRandom.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace placerec::sim
{
namespace
{
double exponential(SimRandom& rng, double mean) { return -mean * std::log(1.0 - rng.uniform()); }

CarLook randomCar(SimRandom& rng)
{
	static const Rgb colours[] = {{200, 200, 205}, {30, 30, 35},  {150, 20, 20}, {20, 50, 120},	{230, 230, 230},
								  {90, 95, 100},   {200, 170, 40}, {40, 90, 60}, {110, 30, 70}, {180, 90, 30}};
	CarLook look;
	look.colour = colours[rng.integer(0, 9)];
	look.length_m = rng.uniform(3.9, 4.9);
	look.width_m = rng.uniform(1.7, 1.9);
	return look;
}

/** An oriented rectangle on the ground: centre, heading, half sizes. */
struct Footprint
{
	double x, y, yaw, half_length, half_width;
};

/** Whether two rectangles overlap (separating axes: the four edge
 * directions). */
bool overlap(const Footprint& a, const Footprint& b)
{
	for (const Footprint* f : {&a, &b})
		for (double axis : {f->yaw, f->yaw + M_PI / 2})
		{
			const double ux = std::cos(axis), uy = std::sin(axis);
			auto extent = [&](const Footprint& r)
			{
				const double c = std::cos(r.yaw - axis), s = std::sin(r.yaw - axis);
				return r.half_length * std::abs(c) + r.half_width * std::abs(s);
			};
			const double gap = std::abs((b.x - a.x) * ux + (b.y - a.y) * uy);
			if (gap > extent(a) + extent(b)) return false;
		}
	return true;
}

/** The vehicle's own footprint: an estate car with half a metre to spare
 * all round (nothing passes closer). */
constexpr double kOwnHalfLength = 2.4 + 0.5, kOwnHalfWidth = 0.95 + 0.4;
}  // namespace

void appendPedestrian(double x, double y, double z, double height_m, const Rgb& clothes, Primitives& out)
{
	const double head = 0.12;
	out.cylinders.push_back({x, y, z, z + height_m - 2 * head, 0.2, Material::Clothing, clothes});
	out.spheres.push_back({x, y, z + height_m - head, head, Material::Clothing, {190, 150, 120}});
}

SceneChanges::SceneChanges(const World& world, const SceneChangeOptions& options, const std::vector<OwnDrive>& drives)
	: m_world(world), m_opts(options), m_drives(drives)
{
	const bool urban = world.profile == Profile::Urban;
	if (!(m_opts.traffic_headway_s > 0)) m_opts.traffic_headway_s = urban ? 30.0 : 120.0;
	if (!(m_opts.pedestrian_headway_s > 0)) m_opts.pedestrian_headway_s = urban ? 12.0 : 0.0;
	if (drives.empty()) return;
	double from = std::numeric_limits<double>::infinity(), to = -from;
	for (const OwnDrive& d : drives)
	{
		from = std::min(from, d.start_s);
		to = std::max(to, d.start_s + d.route->duration());
	}
	// A little before the first drive, so that it meets traffic already
	// on the streets, and a little after the last.
	from -= 10;
	to += 10;
	parkedCars(from, to);
	if (!m_opts.enabled) return;
	passages(TransientKind::Vehicle, m_opts.traffic_headway_s, from, to);
	if (m_opts.pedestrian_headway_s > 0) passages(TransientKind::Pedestrian, m_opts.pedestrian_headway_s, from, to);
}

void SceneChanges::parkedCars(double from, double to)
{
	const double stay = m_opts.parking_stay_s, empty = stay * 0.65 / 0.35;
	for (size_t i = 0; i < m_world.parking.size(); i++)
	{
		const ParkingSpace& space = m_world.parking[i];
		Transient car;
		car.kind = TransientKind::ParkedCar;
		car.x = space.cx;
		car.y = space.cy;
		car.yaw = space.yaw;
		if (!m_opts.enabled)
		{
			if (!space.first) continue;
			car.begin_s = from;
			car.end_s = to;
			car.car = *space.first;
			m_transients.push_back(car);
			continue;
		}
		// Stays and empty spells alternate, each exponential (memoryless:
		// the car there at `from` has as long to go as a new one).
		SimRandom rng = SimRandom::stream(m_world.seed, "parking", i);
		bool taken = space.first.has_value();
		CarLook look = taken ? *space.first : CarLook{};
		for (double t = from; t < to;)
		{
			const double spell = exponential(rng, taken ? stay : empty);
			if (taken)
			{
				car.begin_s = t;
				car.end_s = std::min(t + spell, to);
				car.car = look;
				m_transients.push_back(car);
			}
			t += spell;
			taken = !taken;
			if (taken) look = randomCar(rng);
		}
	}
}

void SceneChanges::passages(TransientKind kind, double headway_s, double from, double to)
{
	const bool vehicles = kind == TransientKind::Vehicle;
	const double lane = laneOffset(m_world.profile), cruise = profileCruiseSpeed(m_world.profile);
	const StreetNetwork& n = m_world.network;
	for (size_t s = 0; s < n.streets.size(); s++)
	{
		const Street& street = n.streets[s];
		// Nobody walks round the roundabout's ring.
		if (!vehicles && street.one_way) continue;
		const double length = StreetAxis(street).length();
		// Vehicles: one arrival stream per direction. Pedestrians: one per
		// side of the street, each walker going either way.
		for (int stream = 0; stream < 2; stream++)
		{
			if (vehicles && stream == 1 && street.one_way) continue;
			SimRandom rng = SimRandom::stream(m_world.seed, vehicles ? "traffic" : "pedestrians", 2 * s + stream);
			const double slowest = vehicles ? 0.75 * cruise : 1.0;
			for (double t = from - length / slowest + exponential(rng, headway_s); t < to; t += exponential(rng, headway_s))
			{
				Transient tr;
				tr.kind = kind;
				tr.street = int(s);
				if (vehicles)
				{
					tr.reversed = stream == 1;
					tr.offset_m = -lane;
					tr.speed_mps = cruise * rng.uniform(0.75, 1.1);
					tr.car = randomCar(rng);
				}
				else
				{
					tr.reversed = rng.chance(0.5);
					// On the sidewalk of side `stream` (left of the street's
					// own direction for 1), 0.5 - 2 m from the kerb.
					const double from_centre = street.width_m / 2 + rng.uniform(0.5, 2.0);
					const double left_of_street = stream == 1 ? from_centre : -from_centre;
					tr.offset_m = tr.reversed ? -left_of_street : left_of_street;
					tr.speed_mps = rng.uniform(1.0, 1.7);
					tr.height_m = rng.uniform(1.55, 1.95);
					tr.clothes = {uint8_t(rng.integer(20, 230)), uint8_t(rng.integer(20, 230)),
								  uint8_t(rng.integer(20, 230))};
				}
				tr.path = pathFor(int(s), tr.reversed, tr.offset_m);
				tr.begin_s = t;
				tr.end_s = t + m_paths[size_t(tr.path)].length() / tr.speed_mps;
				if (tr.end_s < from) continue;
				if (meetsOwnDrive(tr))
					m_withdrawn++;
				else
					m_transients.push_back(tr);
			}
		}
	}
}

int SceneChanges::pathFor(int street, bool reversed, double left)
{
	// Offsets a tenth of a metre apart share a path.
	const auto key = std::make_tuple(street, reversed, std::lround(left * 10));
	const auto found = m_path_index.find(key);
	if (found != m_path_index.end()) return found->second;
	std::vector<Point2> line = m_world.network.streets[size_t(street)].points;
	if (reversed) std::reverse(line.begin(), line.end());
	m_paths.emplace_back(offsetPolyline(line, double(std::get<2>(key)) / 10));
	return m_path_index[key] = int(m_paths.size()) - 1;
}

std::array<double, 3> SceneChanges::poseAt(const Transient& tr, double t_s) const
{
	if (tr.kind == TransientKind::ParkedCar) return {tr.x, tr.y, tr.yaw};
	const StreetAxis& path = m_paths[size_t(tr.path)];
	const double s = std::clamp((t_s - tr.begin_s) * tr.speed_mps, 0.0, path.length());
	const Point2 p = path.at(s, 0);
	return {p[0], p[1], path.yaw(s)};
}

bool SceneChanges::meetsOwnDrive(const Transient& tr) const
{
	const bool car = tr.kind != TransientKind::Pedestrian;
	const double half_length = car ? tr.car.length_m / 2 : 0.3, half_width = car ? tr.car.width_m / 2 : 0.3;
	// A coarse look every half second finds when the two are near (within
	// what both can close in it at 40 m/s), a fine one every 5 cm of time
	// whether they touch.
	constexpr double kCoarse = 0.5, kFine = 0.05, kNear = 30;
	for (const OwnDrive& d : m_drives)
	{
		const double t0 = std::max(tr.begin_s, d.start_s), t1 = std::min(tr.end_s, d.start_s + d.route->duration());
		for (double t = t0; t <= t1; t += kCoarse)
		{
			const auto own = d.route->poseAt(t - d.start_s);
			const auto other = poseAt(tr, t);
			if (std::hypot(own.x - other[0], own.y - other[1]) > kNear) continue;
			for (double u = std::max(t0, t - kCoarse); u <= std::min(t1, t + kCoarse); u += kFine)
			{
				const auto me = d.route->poseAt(u - d.start_s);
				const auto it = poseAt(tr, u);
				if (overlap({me.x, me.y, me.yaw, kOwnHalfLength, kOwnHalfWidth},
							{it[0], it[1], it[2], half_length, half_width}))
					return true;
			}
		}
	}
	return false;
}

Primitives SceneChanges::at(double t_s, double x, double y, double radius_m) const
{
	Primitives out;
	for (const Transient& tr : m_transients)
	{
		if (t_s < tr.begin_s || t_s >= tr.end_s) continue;
		const auto p = poseAt(tr, t_s);
		if (std::hypot(p[0] - x, p[1] - y) > radius_m) continue;
		const double z = m_world.terrain.height(p[0], p[1]);
		if (tr.kind == TransientKind::Pedestrian)
			appendPedestrian(p[0], p[1], z + (m_world.profile == Profile::Urban ? kTownKerbHeightM : 0.0), tr.height_m,
							 tr.clothes, out);
		else
			appendCar(tr.car, p[0], p[1], z, p[2], out.boxes);
	}
	return out;
}

}  // namespace placerec::sim
