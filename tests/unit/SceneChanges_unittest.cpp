/* Multi-sensor place recognition (placerec). */
// Parked cars that come and go, traffic and pedestrians: reproducible,
// at their stationary shares, never in the vehicle's way, and seen by
// both sensors.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/SceneChanges.h>
#include <placerec/sim/StereoRenderer.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <map>

#include "StraightStreetPose.h"

using namespace placerec;
using namespace placerec::sim;
using placerec::test::onAStraightStreet;

namespace
{
constexpr double kNoon = 12 * 3600.0;

SceneChangeOptions changing() { return {}; }

SceneChangeOptions still()
{
	SceneChangeOptions o;
	o.enabled = false;
	return o;
}

/** Which car (its look) stands in each parking space at `t`: -1 for an
 * empty space, else an index into the transients. */
std::vector<long> occupants(const SceneChanges& c, size_t spaces, const World& w, double t)
{
	std::vector<long> who(spaces, -1);
	const auto& all = c.transients();
	for (size_t i = 0; i < all.size(); i++)
	{
		const Transient& tr = all[i];
		if (tr.kind != TransientKind::ParkedCar || t < tr.begin_s || t >= tr.end_s) continue;
		for (size_t k = 0; k < spaces; k++)
			if (w.parking[k].cx == tr.x && w.parking[k].cy == tr.y)
			{
				EXPECT_EQ(who[k], -1) << "two cars in space " << k << " at once";
				who[k] = long(i);
			}
	}
	return who;
}

/** Whether two oriented rectangles overlap, by dense sampling of one's
 * area (slow and obvious: the oracle of SceneChanges' separating axes). */
bool touches(double ax, double ay, double ayaw, double ahl, double ahw, double bx, double by, double byaw, double bhl,
			 double bhw)
{
	const double ca = std::cos(ayaw), sa = std::sin(ayaw), cb = std::cos(byaw), sb = std::sin(byaw);
	for (double u = -bhl; u <= bhl + 1e-9; u += bhl / 8)
		for (double v = -bhw; v <= bhw + 1e-9; v += bhw / 4)
		{
			const double x = bx + cb * u - sb * v - ax, y = by + sb * u + cb * v - ay;
			const double lu = ca * x + sa * y, lv = -sa * x + ca * y;
			if (std::abs(lu) <= ahl && std::abs(lv) <= ahw) return true;
		}
	return false;
}
}  // namespace

TEST(SceneChanges, SameWorldSameChangesAndAStaticSceneKeepsItsFirstCars)
{
	const World w = generateWorld({Profile::Urban, 31, 1400});
	const Route route(w, 10.0);
	const std::vector<OwnDrive> own{{&route, kNoon}};
	const SceneChanges a(w, changing(), own), b(w, changing(), own);
	ASSERT_EQ(a.transients().size(), b.transients().size());
	for (size_t i = 0; i < a.transients().size(); i++)
	{
		EXPECT_EQ(a.transients()[i].begin_s, b.transients()[i].begin_s);
		EXPECT_EQ(a.transients()[i].car.colour, b.transients()[i].car.colour);
	}
	size_t kinds[3] = {0, 0, 0};
	for (const Transient& t : a.transients()) kinds[size_t(t.kind)]++;
	EXPECT_GT(kinds[size_t(TransientKind::ParkedCar)], 30u);
	EXPECT_GT(kinds[size_t(TransientKind::Vehicle)], 50u);
	EXPECT_GT(kinds[size_t(TransientKind::Pedestrian)], 100u);

	const SceneChanges s(w, still(), own);
	size_t firsts = 0;
	for (const ParkingSpace& p : w.parking) firsts += p.first.has_value();
	ASSERT_EQ(s.transients().size(), firsts);
	for (const Transient& t : s.transients())
	{
		EXPECT_EQ(t.kind, TransientKind::ParkedCar);
		EXPECT_LE(t.begin_s, kNoon);
		EXPECT_GE(t.end_s, kNoon + route.duration());
	}
	EXPECT_EQ(s.withdrawn(), 0u);
}

TEST(SceneChanges, ParkedCarsComeAndGoAtTheirStationaryShare)
{
	const World w = generateWorld({Profile::Urban, 32, 3000});
	const Route route(w, 10.0);
	const SceneChanges c(w, changing(), {{&route, kNoon}});
	const size_t n = w.parking.size();
	ASSERT_GT(n, 150u);
	const double t1 = kNoon + 30, t2 = t1 + 300;
	const auto a = occupants(c, n, w, t1), b = occupants(c, n, w, t2);
	size_t taken = 0, changed = 0;
	for (size_t k = 0; k < n; k++)
	{
		taken += a[k] >= 0;
		changed += a[k] != b[k];
	}
	// A third of the spaces taken at any time; five minutes later a car of
	// 600 s mean stay has left a space with chance 1 - e^-0.5 = 0.39 and an
	// empty one (1,114 s mean) has filled with chance 0.24: about 29% of
	// the spaces look different.
	EXPECT_NEAR(double(taken) / n, 0.35, 0.08);
	EXPECT_NEAR(double(changed) / n, 0.29, 0.10);
	std::cout << "parking spaces " << n << ", taken " << taken << ", changed after 300 s " << changed << "\n";
}

TEST(SceneChanges, NothingDrivesOrWalksIntoTheVehicle)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
	{
		const World w = generateWorld({p, 33, 1400});
		const Route route(w, 10.0);
		const SceneChanges c(w, changing(), {{&route, kNoon}});
		EXPECT_GT(c.withdrawn(), 0u) << profileName(p) << ": some passages would have met the vehicle";
		size_t moving = 0;
		for (const Transient& tr : c.transients())
		{
			if (tr.kind == TransientKind::ParkedCar) continue;
			moving++;
			const bool car = tr.kind == TransientKind::Vehicle;
			const double hl = car ? tr.car.length_m / 2 : 0.2, hw = car ? tr.car.width_m / 2 : 0.2;
			const double t0 = std::max(tr.begin_s, kNoon), t1 = std::min(tr.end_s, kNoon + route.duration());
			for (double t = t0; t < t1; t += 0.02)
			{
				const auto me = route.poseAt(t - kNoon);
				const auto it = c.poseAt(tr, t);
				if (std::hypot(me.x - it[0], me.y - it[1]) > 8) continue;
				ASSERT_FALSE(touches(me.x, me.y, me.yaw, 2.4, 0.95, it[0], it[1], it[2], hl, hw))
					<< profileName(p) << " kind " << int(tr.kind) << " at t " << t - kNoon;
			}
			// Moving along its heading at its speed.
			if (tr.end_s - tr.begin_s > 2)
			{
				const double tm = (tr.begin_s + tr.end_s) / 2;
				const auto q0 = c.poseAt(tr, tm), q1 = c.poseAt(tr, tm + 0.2);
				const double dx = q1[0] - q0[0], dy = q1[1] - q0[1];
				EXPECT_NEAR(std::hypot(dx, dy), 0.2 * tr.speed_mps, 0.05 * tr.speed_mps + 0.01);
				EXPECT_GT(dx * std::cos(q0[2]) + dy * std::sin(q0[2]), 0.9 * std::hypot(dx, dy));
			}
		}
		EXPECT_GT(moving, 20u) << profileName(p);
	}
}

TEST(SceneChanges, BothSensorsSeeWhatIsThereAtTheirInstant)
{
	const World w = generateWorld({Profile::Urban, 34, 1400});
	const mrpt::math::TPose3D pose = onAStraightStreet(w);
	// A car and a pedestrian 10 and 7 m ahead of the vehicle, in its lane.
	Primitives there;
	const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
	appendCar({}, pose.x + 12 * c, pose.y + 12 * s, 0, pose.yaw, there.boxes);
	appendPedestrian(pose.x + 7 * c + 1.5 * s, pose.y + 7 * s - 1.5 * c, 0, 1.8, {200, 30, 30}, there);

	LidarSimOptions opts;
	opts.azimuth_resolution_deg = 1.0;
	opts.dropout = 0;
	const LidarSimulator lidar(w, opts);
	const auto without = lidar.sweep(pose, 3), with = lidar.sweep(pose, 3, &there);
	// Column 0 looks straight ahead; the beams level with the car's body
	// return from its rear (12 - 2.2 m ahead, the lidar 0.2 m forward).
	const auto& beams = lidar.beams();
	size_t on_car = 0;
	for (size_t r = 0; r < beams.beams(); r++)
	{
		const double e = beams.elevation_rad[r];
		const double at_car = (12 - 2.2 - opts.mount_x_m) * std::tan(e) + opts.mount_z_m;
		if (at_car < 0.4 || at_car > 1.0) continue;
		const double range = with.image.range[r * with.image.columns] * with.image.range_resolution_m;
		EXPECT_NEAR(range * std::cos(e), 12 - 2.2 - opts.mount_x_m, 0.1) << "beam " << r;
		EXPECT_NE(with.image.range[r * with.image.columns], without.image.range[r * without.image.columns]);
		on_car++;
	}
	EXPECT_GT(on_car, 2u);

	StereoRigOptions rig;
	StereoRenderer camera(w, daylightAt(12), rig);
	cv::Mat l0, r0, l1, r1;
	camera.render(pose, 1, l0, r0);
	camera.render(pose, 1, l1, r1, &there);
	// The car covers the middle of the image, below the horizon.
	const cv::Rect middle(rig.width / 2 - 20, rig.height / 2 + 10, 40, 30);
	EXPECT_GT(cv::norm(l0(middle), l1(middle), cv::NORM_L1) / middle.area(), 10.0);
	// The same frame without them again is the frame without them.
	cv::Mat l2, r2;
	camera.render(pose, 1, l2, r2);
	EXPECT_EQ(cv::norm(l0, l2, cv::NORM_L1), 0.0);
}
