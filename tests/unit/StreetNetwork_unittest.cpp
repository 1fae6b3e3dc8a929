/* Multi-sensor place recognition (placerec). */
// The simulator's street networks and route plans: varied per seed, planar,
// drivable, and with every kind of revisit in their ground truth.
#include <gtest/gtest.h>
#include <placerec/sim/RayCaster.h>
#include <placerec/sim/RoadMap.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/RoutePlan.h>
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/StreetNetwork.h>
#include <placerec/sim/World.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace placerec::sim;

namespace
{
/** Exact distance from a point to the nearest carriageway edge (the slow
 * oracle of RoadMap). */
double exactClearance(const StreetNetwork& n, double x, double y)
{
	double best = 1e18;
	for (const Street& s : n.streets)
		for (size_t k = 1; k < s.points.size(); k++)
		{
			const auto& a = s.points[k - 1];
			const auto& b = s.points[k];
			const double dx = b[0] - a[0], dy = b[1] - a[1];
			const double u = std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
			best = std::min(best, std::hypot(x - a[0] - u * dx, y - a[1] - u * dy) - s.width_m / 2);
		}
	return best;
}

/** A network's shape, rounded to metres: two seeds' networks differ when
 * these differ. */
std::vector<std::array<long, 2>> shapeOf(const StreetNetwork& n)
{
	std::vector<std::array<long, 2>> s;
	for (const Point2& p : n.nodes) s.push_back({std::lround(p[0]), std::lround(p[1])});
	return s;
}
}  // namespace

TEST(SimNetwork, TenSeedsGiveTenDifferentNetworksAndRoutesWithEveryKindOfRevisit)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
	{
		std::set<std::vector<std::array<long, 2>>> shapes;
		std::set<std::vector<DirectedStreet>> routes;
		std::set<size_t> junction_counts;
		for (uint64_t seed = 1001; seed <= 1010; seed++)
		{
			const World w = generateWorld({p, seed, 3000});
			const Route route(w, p == Profile::Urban ? 8.0 : 11.0);
			shapes.insert(shapeOf(w.network));
			routes.insert(route.plan().steps);
			junction_counts.insert(w.network.nodes.size());
			const std::string what = std::string(profileName(p)) + " seed " + std::to_string(seed);

			// Not a grid: dead ends, T-junctions, curved streets; in towns,
			// junctions of five or more arms and a roundabout.
			const auto degree = w.network.degrees();
			EXPECT_GE(std::count(degree.begin(), degree.end(), 1), 1) << what;
			EXPECT_GE(std::count(degree.begin(), degree.end(), 3), 1) << what;
			EXPECT_TRUE(std::any_of(w.network.streets.begin(), w.network.streets.end(),
									[](const Street& s) { return s.points.size() > 2 && !s.one_way; }))
				<< what;
			if (p == Profile::Urban)
			{
				EXPECT_GE(*std::max_element(degree.begin(), degree.end()), 5) << what;
				EXPECT_GT(w.network.roundabout_radius_m, 0) << what;
			}

			// Revisits of every kind, one of them after a long gap.
			bool kinds[3] = {false, false, false};
			double longest_gap = 0;
			for (const RouteRevisit& r : route.revisits())
			{
				kinds[int(r.kind)] = true;
				longest_gap = std::max(longest_gap, r.gap_s);
				EXPECT_LE(r.earlier_end_m, r.start_m + 1e-9) << what;
			}
			EXPECT_TRUE(kinds[int(RevisitKind::SameDirection)]) << what;
			EXPECT_TRUE(kinds[int(RevisitKind::OppositeDirection)]) << what;
			EXPECT_TRUE(kinds[int(RevisitKind::Crossing)]) << what;
			EXPECT_GT(longest_gap, route.duration() / 3) << what;
			EXPECT_GT(route.length(), 2400.0) << what;
			EXPECT_LT(route.length(), 4500.0) << what;
		}
		EXPECT_EQ(shapes.size(), 10u) << profileName(p);
		EXPECT_EQ(routes.size(), 10u) << profileName(p);
		EXPECT_GE(junction_counts.size(), 3u) << profileName(p) << ": networks of different sizes";
	}
}

TEST(SimNetwork, SameSeedSameNetworkAndPlan)
{
	const StreetNetwork a = generateStreetNetwork(Profile::Urban, 77, 3000);
	const StreetNetwork b = generateStreetNetwork(Profile::Urban, 77, 3000);
	ASSERT_EQ(a.streets.size(), b.streets.size());
	for (size_t i = 0; i < a.streets.size(); i++) EXPECT_EQ(a.streets[i].points, b.streets[i].points);
	EXPECT_EQ(planRoute(a, Profile::Urban, 77, 3000).steps, planRoute(b, Profile::Urban, 77, 3000).steps);
}

TEST(SimNetwork, BlocksTileTheAreaInsideTheOutline)
{
	for (uint64_t seed : {3, 4, 5})
		for (Profile p : {Profile::Urban, Profile::Rural, Profile::Lighting})
		{
			const StreetNetwork n = generateStreetNetwork(p, seed, 3000);
			const auto outline = n.boundary();
			double blocks = 0;
			for (const auto& b : n.blocks())
			{
				EXPECT_GT(n.area(b), 0);
				blocks += n.area(b);
			}
			// Dead ends add no area; every bounded face is a block here.
			EXPECT_NEAR(blocks, n.area(outline), 1e-6 * blocks) << profileName(p) << seed;
			for (size_t k = 0; k < outline.size(); k++)
				EXPECT_EQ(n.endOf(outline[k]), n.startOf(outline[(k + 1) % outline.size()]));
		}
}

TEST(SimNetwork, PlansAreDrivable)
{
	for (uint64_t seed = 1; seed <= 6; seed++)
		for (Profile p : {Profile::Urban, Profile::Rural, Profile::Lighting})
		{
			const StreetNetwork n = generateStreetNetwork(p, seed, 3000);
			const RoutePlan plan = planRoute(n, p, seed, 3000);
			ASSERT_GE(plan.steps.size(), 4u);
			const auto degree = n.degrees();
			for (size_t k = 0; k < plan.steps.size(); k++)
			{
				const DirectedStreet d = plan.steps[k];
				EXPECT_TRUE(n.drivable(d)) << "one-way street driven the wrong way";
				EXPECT_GE(degree[size_t(n.endOf(d))], 2) << "entered a dead end";
				if (k == 0) continue;
				EXPECT_EQ(n.endOf(plan.steps[k - 1]), n.startOf(d)) << "steps " << k - 1 << ", " << k << " do not meet";
				EXPECT_NE(plan.steps[k - 1], reversedOf(d)) << "turned back at step " << k;
			}
			if (p == Profile::Lighting)
				EXPECT_EQ(n.endOf(plan.steps.back()), n.startOf(plan.steps.front())) << "the loop closes";
		}
}

TEST(SimNetwork, RoadMapAgreesWithTheExactDistance)
{
	const World w = generateWorld({Profile::Urban, 9, 3000});
	SimRandom r(5);
	for (int i = 0; i < 2000; i++)
	{
		const double x = r.uniform(w.min_x, w.max_x), y = r.uniform(w.min_y, w.max_y);
		const double exact = exactClearance(w.network, x, y);
		if (exact > 29) continue;
		EXPECT_NEAR(w.road_map.clearance(x, y), exact, 0.3) << x << ", " << y;
	}
}

TEST(SimNetwork, NothingStandsOnARoadButParkedCars)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
	{
		const World w = generateWorld({p, 12, 3000});
		for (const Building& b : w.buildings)
		{
			const Box& x = w.boxes[b.box];
			const double c = std::cos(x.yaw), s = std::sin(x.yaw);
			for (auto [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
				EXPECT_GT(exactClearance(w.network, x.cx + c * u * x.half_x - s * v * x.half_y,
										 x.cy + s * u * x.half_x + c * v * x.half_y),
						  1.5)
					<< profileName(p) << " building at " << x.cx << ", " << x.cy;
		}
		for (const Cylinder& c : w.cylinders)
			if (c.material != Material::Kerb) EXPECT_GT(exactClearance(w.network, c.cx, c.cy), 0.0);
		for (const ParkingSpace& space : w.parking) EXPECT_LT(exactClearance(w.network, space.cx, space.cy), 0.0);
		if (p == Profile::Urban) EXPECT_GT(w.parking.size(), 50u);
	}
}

TEST(SimNetwork, NothingStandsInsideABuilding)
{
	// Buildings do not overlap, and no trunk, silo, bale or post stands in
	// one: every rectangle and cylinder claims its ground before the next
	// is placed (five rural seeds: farmsteads put barns beside houses; one
	// urban: the outskirts are placed after the street fronts).
	auto inside = [](const Box& b, double x, double y, double grow)
	{
		const double c = std::cos(b.yaw), s = std::sin(b.yaw);
		const double u = c * (x - b.cx) + s * (y - b.cy), v = -s * (x - b.cx) + c * (y - b.cy);
		return std::abs(u) < b.half_x + grow && std::abs(v) < b.half_y + grow;
	};
	for (uint64_t seed = 1; seed <= 6; seed++)
	{
		// Seed 6: an urban world, its street fronts and outskirts.
		const World w = generateWorld({seed == 6 ? Profile::Urban : Profile::Rural, seed, 3000});
		ASSERT_GT(w.buildings.size(), 4u);
		for (size_t i = 0; i < w.buildings.size(); i++)
		{
			const Box& a = w.boxes[w.buildings[i].box];
			for (size_t j = 0; j < w.buildings.size(); j++)
			{
				if (i == j) continue;
				const Box& b = w.boxes[w.buildings[j].box];
				const double c = std::cos(a.yaw), s = std::sin(a.yaw);
				// A's corners, edge midpoints and centre lie outside B.
				for (double u : {-1.0, 0.0, 1.0})
					for (double v : {-1.0, 0.0, 1.0})
						EXPECT_FALSE(inside(b, a.cx + c * u * a.half_x - s * v * a.half_y, a.cy + s * u * a.half_x + c * v * a.half_y, 0))
							<< "seed " << seed << ": building " << i << " overlaps building " << j;
			}
			for (const Cylinder& cyl : w.cylinders)
				EXPECT_FALSE(inside(a, cyl.cx, cyl.cy, cyl.radius))
					<< "seed " << seed << ": a " << materialName(cyl.material) << " at " << cyl.cx << ", " << cyl.cy
					<< " stands in building " << i;
		}
	}
}

// A city does not end at its last street: looking out of it (down a dead
// end, out of a corner, between two houses of the outer streets) the
// camera meets more city, not bare ground up to the horizon. Every route
// pose of five urban seeds casts a fan of level rays over the camera's
// field of view (90 degrees, at its height); hardly any escapes the city
// (0.2 - 1.4% of them; 11 - 14% when the city stopped at its streets).
TEST(SimNetwork, TheCityGoesOnBeyondItsOutermostStreets)
{
	for (uint64_t seed = 1; seed <= 5; seed++)
	{
		const World w = generateWorld({Profile::Urban, seed, 1360});
		const RayCaster caster(w);
		const Route route(w, 10.0);
		size_t rays = 0, escaped = 0;
		for (double t = 0; t <= route.duration(); t += 1.0)
		{
			const auto pose = route.poseAt(t);
			for (int k = -9; k <= 9; k++)
			{
				const double a = pose.yaw + k * 5 * M_PI / 180;
				const double o[3] = {pose.x, pose.y, pose.z + 1.65}, d[3] = {std::cos(a), std::sin(a), 0};
				rays++;
				escaped += !caster.cast(o, d, 400.0, true).has_value();
			}
		}
		ASSERT_GT(rays, 1000u);
		EXPECT_LT(double(escaped) / double(rays), 0.02) << "seed " << seed << ": " << escaped << " of " << rays;
	}
	// The outskirts are built behind the street fronts, off every road.
	const World w = generateWorld({Profile::Urban, 12, 3000});
	for (const Building& b : w.buildings)
	{
		const Box& x = w.boxes[b.box];
		EXPECT_GT(exactClearance(w.network, x.cx, x.cy), 1.5) << x.cx << ", " << x.cy;
		EXPECT_TRUE(x.cx >= w.min_x && x.cx <= w.max_x && x.cy >= w.min_y && x.cy <= w.max_y);
	}
}
