/* Multi-sensor place recognition (placerec). */
// The simulator's worlds, route, lidar and cameras against the geometry
// they are generated from.
#include <gtest/gtest.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/features/SiftScales.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/StereoRenderer.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>

#include "StraightStreetPose.h"
#include "TestData.h"
#include "sim/Textures.h"

using namespace placerec;
using namespace placerec::sim;
using placerec::test::onAStraightStreet;

namespace
{
World urbanWorld(uint64_t seed = 7) { return generateWorld({Profile::Urban, seed, 3000}); }

double headingDifference(double a, double b)
{
	double d = std::fmod(std::abs(a - b), 2 * M_PI);
	return d > M_PI ? 2 * M_PI - d : d;
}

/** The decoded cloud of a simulated sweep, through the reader's own path
 * (the CObservationRotatingScan the simulator writes, and the beam table its
 * lidarModel names). */
LidarCloud decode(const SimulatedSweep& s)
{
	const auto obs = rotatingScanObservation(s, 1.0, 120.0);
	LidarReadingOptions opts;
	opts.max_range_m = 200;
	auto cloud = lidarCloudFromObservation(*obs, opts);
	EXPECT_TRUE(cloud.has_value());
	return cloud ? *cloud : LidarCloud{};
}
}  // namespace

TEST(SimRandom, StreamsAreReproducibleAndIndependent)
{
	SimRandom a = SimRandom::stream(5, "world"), b = SimRandom::stream(5, "world");
	SimRandom c = SimRandom::stream(5, "lidar"), d = SimRandom::stream(6, "world");
	int same_other = 0, same_seed = 0;
	double sum = 0, sum2 = 0;
	for (int i = 0; i < 1000; i++)
	{
		const uint64_t x = a.next();
		EXPECT_EQ(x, b.next());
		same_other += x == c.next();
		same_seed += x == d.next();
		const double n = a.normal();
		b.normal();
		sum += n;
		sum2 += n * n;
	}
	EXPECT_EQ(same_other, 0);
	EXPECT_EQ(same_seed, 0);
	EXPECT_NEAR(sum / 1000, 0.0, 0.1);
	EXPECT_NEAR(sum2 / 1000, 1.0, 0.1);
}

TEST(SimWorld, SameSeedSameWorldAndLookAlikeBuildings)
{
	const World a = urbanWorld(11), b = urbanWorld(11), c = urbanWorld(12);
	ASSERT_EQ(a.boxes.size(), b.boxes.size());
	for (size_t i = 0; i < a.boxes.size(); i++)
	{
		EXPECT_EQ(a.boxes[i].cx, b.boxes[i].cx);
		EXPECT_EQ(a.boxes[i].height, b.boxes[i].height);
	}
	EXPECT_NE(a.boxes.size() == c.boxes.size() && a.boxes[5].cx == c.boxes[5].cx, true);
	EXPECT_GT(a.buildings.size(), 100u);
	size_t twins = 0;
	for (const Building& bl : a.buildings)
		if (bl.twin_of >= 0)
		{
			twins++;
			EXPECT_EQ(bl.style.seed, a.buildings[size_t(bl.twin_of)].style.seed);
		}
	EXPECT_GE(twins, 3u);
	EXPECT_THROW(parseProfile("suburban"), std::invalid_argument);
}

TEST(SimRoute, RevisitsPlacesInBothDirections)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
	{
		const World w = generateWorld({p, 3, 3000});
		const Route route(w, p == Profile::Urban ? 8.0 : 11.0);
		EXPECT_GT(route.length(), 2800.0);
		std::vector<mrpt::math::TPose3D> frames;
		std::vector<double> times;
		for (double t = 0; t <= route.duration(); t += 0.5)
		{
			frames.push_back(route.poseAt(t));
			times.push_back(t);
		}
		// Consecutive frames at realistic speeds: never faster than cruise.
		for (size_t i = 1; i < frames.size(); i++)
			EXPECT_LE(std::hypot(frames[i].x - frames[i - 1].x, frames[i].y - frames[i - 1].y), 0.5 * 11.0 + 1e-6);
		size_t same = 0, reverse = 0;
		for (size_t i = 0; i < frames.size(); i++)
			for (size_t j = i + 1; j < frames.size(); j++)
			{
				if (times[j] - times[i] <= 60) continue;
				if (std::hypot(frames[i].x - frames[j].x, frames[i].y - frames[j].y) > 5) continue;
				const double dh = headingDifference(frames[i].yaw, frames[j].yaw);
				same += dh < M_PI / 4;
				reverse += dh > 3 * M_PI / 4;
			}
		EXPECT_GT(same, 50u) << profileName(p);
		EXPECT_GT(reverse, 50u) << profileName(p);
	}
}

// The odometry is the truth sampled at 10 Hz, and a frame between two
// samples is placed by interpolating them; both hold only if the heading
// turns smoothly and points where the vehicle goes (no crabbing).
TEST(SimRoute, HeadingTurnsSmoothlyAlongTheDirectionOfMotion)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
		for (uint64_t seed : {3, 8})
		{
			const World w = generateWorld({p, seed, 3000});
			const Route route(w, p == Profile::Urban ? 8.0 : 11.0);
			double worst_step = 0, worst_crab = 0, worst_between = 0, worst_clearance = -1e9;
			const double dt = 0.02;
			for (double t = 0.1; t + 0.1 < route.duration(); t += dt)
			{
				const auto a = route.poseAt(t), b = route.poseAt(t + dt);
				worst_clearance = std::max(worst_clearance, w.road_map.clearance(a.x, a.y));
				worst_step = std::max(worst_step, headingDifference(a.yaw, b.yaw));
				const auto before = route.poseAt(t - 0.05), after = route.poseAt(t + 0.05);
				if (std::hypot(after.x - before.x, after.y - before.y) > 0.05)
					worst_crab = std::max(
						worst_crab, headingDifference(a.yaw, std::atan2(after.y - before.y, after.x - before.x)));
				// Half way between two 10 Hz samples.
				const auto s0 = route.poseAt(t - 0.05), s1 = route.poseAt(t + 0.05);
				const double mid = s0.yaw + std::remainder(s1.yaw - s0.yaw, 2 * M_PI) / 2;
				worst_between = std::max(worst_between, headingDifference(a.yaw, mid));
			}
			const double deg = M_PI / 180;
			std::cout << profileName(p) << " " << seed << ": heading step " << worst_step / deg << " deg in "
					  << dt << " s, crab " << worst_crab / deg << " deg, between 10 Hz samples "
					  << worst_between / deg << " deg, nearest the road's edge " << -worst_clearance << " m\n";
			// Before the path was smoothed and the heading taken from its
			// tangent: steps of 8 - 15 degrees in 0.02 s, crabbing by 15 - 51
			// degrees and 4 - 7 off half way between two samples. Corners
			// turn at 1 - 1.5 rad/s; the sharpest turns (135 degrees at an
			// acute junction of rural 3, its Bezier legs 2.5 m) at up to 4.
			EXPECT_LT(worst_step, 5.0 * dt) << profileName(p) << " " << seed;
			EXPECT_LT(worst_crab, 1.5 * deg) << profileName(p) << " " << seed;
			EXPECT_LT(worst_between, 2.0 * deg) << profileName(p) << " " << seed;
			// Smoothing rounds corners, but never off the carriageway.
			EXPECT_LT(worst_clearance, -0.3) << profileName(p) << " " << seed;
		}
}

TEST(SimRoute, FollowsTheTerrain)
{
	const World w = generateWorld({Profile::Rural, 3, 3000});
	ASSERT_FALSE(w.terrain.waves.empty());
	const Route route(w, 11.0);
	double max_pitch = 0;
	for (double t = 0; t < route.duration(); t += 3)
	{
		const auto p = route.poseAt(t);
		EXPECT_NEAR(p.z, w.terrain.height(p.x, p.y), 1e-9);
		max_pitch = std::max(max_pitch, std::abs(p.pitch));
	}
	EXPECT_GT(max_pitch, 0.005);  // gentle relief, not flat
	EXPECT_LT(max_pitch, 0.2);
}

TEST(SimLidar, RingsHaveTheModelsAnglesAndHitTheGround)
{
	for (Profile p : {Profile::Urban, Profile::Rural})
	{
		const World w = generateWorld({p, 4, 3000});
		const Route route(w, 8.0);
		LidarSimOptions opts;
		opts.azimuth_resolution_deg = 0.4;
		const LidarSimulator lidar(w, opts);
		const auto pose = route.poseAt(20.0);
		const SimulatedSweep sweep = lidar.sweep(pose, 1);
		EXPECT_EQ(sweep.lidar_model, "PLACEREC_SIM_HDL64E");
		EXPECT_EQ(sweep.image.rows, 64);
		const LidarCloud cloud = decode(sweep);
		ASSERT_GT(cloud.size(), 20000u);
		ASSERT_TRUE(cloud.isOrganised());
		const BeamTable& beams = lidar.beams();
		EXPECT_NEAR(beams.elevation_rad.front() * 180 / M_PI, -24.8, 1e-9);
		EXPECT_NEAR(beams.elevation_rad.back() * 180 / M_PI, 2.0, 1e-9);

		const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(pose) + mrpt::poses::CPose3D(sweep.sensor_on_vehicle);
		size_t low = 0, on_ground = 0, near_vehicle = 0;
		std::vector<size_t> per_ring(64, 0);
		for (size_t i = 0; i < cloud.size(); i++)
		{
			const auto& q = cloud.points_sensor[i];
			const double elev = std::atan2(q.z(), std::hypot(q.x(), q.y()));
			// Range noise moves points along the beam: the angle stays.
			EXPECT_NEAR(elev, beams.elevation_rad[cloud.ring[i]], 2e-4);
			per_ring[cloud.ring[i]]++;
			near_vehicle += std::hypot(q.x(), q.y()) < 1.5;
			if (cloud.ring[i] >= 12) continue;
			low++;
			mrpt::math::TPoint3D g;
			sensor.composePoint(q.x(), q.y(), q.z(), g.x, g.y, g.z);
			on_ground += std::abs(g.z - w.terrain.height(g.x, g.y)) < 0.08;
		}
		EXPECT_EQ(near_vehicle, 0u);  // the ego-vehicle's blind spot
		for (size_t r = 0; r < 40; r++) EXPECT_GT(per_ring[r], 200u) << "ring " << r;
		// The steepest beams mostly meet the road or the terrain.
		EXPECT_GT(double(on_ground) / low, 0.6) << profileName(p);
	}
}

TEST(SimLidar, SweepIsReproducibleAndNoiseDependsOnTheSeed)
{
	const World w = urbanWorld();
	LidarSimOptions opts;
	opts.azimuth_resolution_deg = 1.0;
	const LidarSimulator lidar(w, opts);
	const mrpt::math::TPose3D pose{30, -1.8, 0, 0, 0, 0};
	const auto a = lidar.sweep(pose, 9), b = lidar.sweep(pose, 9), c = lidar.sweep(pose, 10);
	EXPECT_EQ(a.image.range, b.image.range);
	EXPECT_NE(a.image.range, c.image.range);
	EXPECT_THROW(simulatedLidarModelName("hdl128"), std::invalid_argument);
}

TEST(SimLidar, FoliageReturnsComeFromInsideTheCrownAndSomeBeamsPassThrough)
{
	// One clump of leaves 10 m ahead of the sensor and a wall 15 m behind
	// it; then the same clump made solid.
	World w = generateWorld({Profile::Rural, 4, 3000});
	w.boxes.clear();
	w.cylinders.clear();
	w.spheres.clear();
	w.terrain.waves.clear();
	const double cx = (w.min_x + w.max_x) / 2, cy = (w.min_y + w.max_y) / 2, r = 2.0;
	LidarSimOptions opts;
	opts.azimuth_resolution_deg = 0.2;
	const mrpt::math::TPose3D pose{cx - 10.2, cy, 0, 0, 0, 0};
	w.boxes.push_back({cx + 15, cy, 0, 0.5, 12, 8, 0, Material::Facade, {150, 150, 150}, -1});
	struct Seen
	{
		size_t on_crown = 0, inside = 0, behind = 0;
	};
	auto look = [&](Material m)
	{
		w.spheres = {{cx, cy, opts.mount_z_m, r, m, {40, 90, 30}}};
		const LidarSimulator lidar(w, opts);
		const LidarCloud cloud = decode(lidar.sweep(pose, 3));
		Seen seen;
		for (const auto& q : cloud.points_sensor)
		{
			// Beams aimed at the clump: within its angular radius.
			const double along = q.x(), off = std::hypot(q.y(), q.z());
			if (along <= 0 || std::atan2(off, along) > std::asin(r / 10.0) * 0.9) continue;
			const double from_centre = std::sqrt((q.x() - 10) * (q.x() - 10) + q.y() * q.y() + q.z() * q.z());
			if (along > 20)
				seen.behind++;
			else if (from_centre < r + 0.2)
			{
				seen.on_crown++;
				seen.inside += from_centre < r - 0.25;
			}
		}
		return seen;
	};
	const Seen leaves = look(Material::Foliage), solid = look(Material::Facade);
	std::cout << "beams at the clump: leaves " << leaves.on_crown << " returns (" << leaves.inside << " deep inside), "
			  << leaves.behind << " through; solid " << solid.on_crown << " (" << solid.inside << "), " << solid.behind << "\n";
	ASSERT_GT(solid.on_crown, 200u);
	EXPECT_EQ(solid.behind, 0u);
	EXPECT_LT(solid.inside, solid.on_crown / 50);
	// About a quarter of the beams pass through the leaves (foliage_gap) ...
	const double through = double(leaves.behind) / double(leaves.behind + leaves.on_crown);
	EXPECT_GT(through, 0.15);
	EXPECT_LT(through, 0.35);
	// ... and those that return come from leaves inside the clump.
	EXPECT_GT(double(leaves.inside) / double(leaves.on_crown), 0.25);
}

TEST(SimTextures, EveryPieceOfGroundIsItsOwn)
{
	// Consecutive seeds are consecutive pieces of a road or verge: two
	// equal pieces would show the camera the same stones at two places.
	for (uint64_t s = 100; s < 108; s++)
	{
		const cv::Mat a = roadTexture(true, 6, 6, s), b = roadTexture(true, 6, 6, s + 1);
		ASSERT_EQ(a.size(), b.size());
		EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / double(a.total()), 10.0) << "road pieces " << s << ", " << s + 1;
		const cv::Mat c = groundPatch(GroundCover::Meadow, 6, 5, 24, s), d = groundPatch(GroundCover::Meadow, 6, 5, 24, s + 1);
		EXPECT_GT(cv::norm(c, d, cv::NORM_L1) / double(c.total()), 10.0) << "verges " << s << ", " << s + 1;
	}
	const cv::Mat again = roadTexture(true, 6, 6, 100);
	EXPECT_EQ(cv::norm(again, roadTexture(true, 6, 6, 100), cv::NORM_L1), 0.0);
}

TEST(SimCamera, RuralFramesHaveDetailAtEveryScaleOfARealPhotograph)
{
	// A real photograph (Debian's mrpt-common: a stereo calibration shot)
	// against the mean of rural frames along a route, by SIFT keypoint size
	// from the pipeline's smallest (4 px) to 16 px. Above 16 px the photo's
	// checkerboard squares dominate: the README compares all bands with a
	// street photograph too.
	const cv::Mat photo = cv::imread(test::mrptDataset("stereo-calib/0_left.jpg"), cv::IMREAD_GRAYSCALE);
	ASSERT_FALSE(photo.empty());
	const SiftScaleCounts reference = countSiftScales(photo);
	const World w = generateWorld({Profile::Rural, 7, 3000});
	const Route route(w, 10.0);
	StereoRenderer renderer(w, daylightAt(12), StereoRigOptions{});
	SiftScaleCounts rural;
	const int n = 6;
	for (int k = 0; k < n; k++)
	{
		cv::Mat L, R, grey;
		renderer.render(route.poseAt(12.0 + 25.0 * k), uint64_t(k), L, R);
		cv::cvtColor(L, grey, cv::COLOR_BGR2GRAY);
		const auto c = countSiftScales(grey);
		for (size_t b = 0; b < SiftScaleCounts::kBands; b++) rural.counts[b] += c.counts[b] / n;
	}
	for (size_t b = 0; b < SiftScaleCounts::kBands; b++)
		std::cout << SiftScaleCounts::bandName(b) << ": rural " << rural.counts[b] << ", photograph " << reference.counts[b] << "\n";
	for (size_t b = 1; b <= 2; b++) EXPECT_GE(rural.counts[b], reference.counts[b]) << SiftScaleCounts::bandName(b);
	EXPECT_GT(rural.total(), 700.0);
}

namespace
{
void expectExactPinholeStereo(const StereoRigOptions& rig, double rows_tolerance_px = 1.0)
{
	const World w = urbanWorld();
	StereoRenderer renderer(w, daylightAt(12), rig);
	const mrpt::img::TCamera K = renderer.intrinsics();
	EXPECT_NEAR(K.fx(), rig.width / 2.0 / std::tan(22.5 * M_PI / 180), 1e-9);
	const mrpt::math::TPose3D vehicle = onAStraightStreet(w);
	const mrpt::poses::CPose3D left = mrpt::poses::CPose3D(vehicle) + mrpt::poses::CPose3D(renderer.leftCameraOnVehicle());
	// Markers at known depths, off the optical axis, seen by both cameras.
	struct Case
	{
		double x, y, z;	 // in the left camera frame
	};
	const mrpt::poses::CPose3D right = left + mrpt::poses::CPose3D(renderer.rightCameraOnLeft());
	for (const Case& c : {Case{0.6, -0.4, 6.0}, Case{-1.0, 0.3, 12.0}, Case{1.5, -0.8, 20.0}})
	{
		// The marker is found as what changed when it was added.
		StereoRenderer& r = renderer;
		cv::Mat L0, R0, L1, R1;
		r.renderRadiance(left.asTPose(), L0);
		r.renderRadiance(right.asTPose(), R0);
		mrpt::math::TPoint3D p;
		left.composePoint(c.x, c.y, c.z, p.x, p.y, p.z);
		r.addMarker(p, 0.25, {255, 0, 255});
		r.renderRadiance(left.asTPose(), L1);
		r.renderRadiance(right.asTPose(), R1);
		auto centroid = [](const cv::Mat& before, const cv::Mat& after)
		{
			cv::Mat diff, grey, mask;
			cv::absdiff(before, after, diff);
			cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
			cv::threshold(grey, mask, 20, 255, cv::THRESH_BINARY);
			const cv::Moments m = cv::moments(mask, true);
			EXPECT_GT(m.m00, 10.0);
			return cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
		};
		const cv::Point2d pl = centroid(L0, L1), pr = centroid(R0, R1);
		const double u = K.fx() * c.x / c.z + K.cx(), v = K.fy() * c.y / c.z + K.cy();
		// Pixel centres: OpenGL samples at +0.5, the moments count from 0.
		EXPECT_NEAR(pl.x + 0.5, u, 1.0) << c.z;
		EXPECT_NEAR(pl.y + 0.5, v, 1.0) << c.z;
		EXPECT_NEAR(pl.y, pr.y, rows_tolerance_px);
		EXPECT_NEAR(pl.x - pr.x, K.fx() * 0.24 / c.z, 1.0) << "disparity at " << c.z << " m";
		EXPECT_EQ(L1.cols, rig.width);
		EXPECT_EQ(L1.rows, rig.height);
	}
}
}  // namespace

TEST(SimCamera, StereoPairObeysTheBaselineAndFocalLength) { expectExactPinholeStereo(StereoRigOptions{}); }

TEST(SimCamera, KittiSizedPairsRenderExactlyToo)
{
	// 1241 columns: MRPT's frame buffer read-back overran rows whose width
	// is not a multiple of 4; the renderer pads and crops.
	StereoRigOptions kitti;
	kitti.width = 1241;
	kitti.height = 376;
	// A marker covers 2.3 times the pixels at this focal length, and its
	// centroid carries what each view's scene hides of it (seen: 1.07 px).
	expectExactPinholeStereo(kitti, 1.5);
}

TEST(SimCamera, NoonImagesAreRichInSiftAndDuskImagesAreNot)
{
	const World w = urbanWorld();
	const Route route(w, 8.0);
	auto sift = cv::SIFT::create();
	auto meanKeypoints = [&](double hour)
	{
		StereoRenderer r(w, daylightAt(hour), StereoRigOptions{});
		double total = 0;
		const int n = 5;
		for (int k = 0; k < n; k++)
		{
			cv::Mat L, R, grey;
			r.render(route.poseAt(15.0 + 40.0 * k), uint64_t(k), L, R);
			cv::cvtColor(L, grey, cv::COLOR_BGR2GRAY);
			std::vector<cv::KeyPoint> kp;
			sift->detect(grey, kp);
			total += double(kp.size());
		}
		return total / n;
	};
	const double noon = meanKeypoints(12), night = meanKeypoints(21);
	std::cout << "mean SIFT keypoints of 5 urban frames: noon " << noon << ", 21:00 " << night << "\n";
	EXPECT_GE(noon, 500.0);
	EXPECT_LT(night, noon / 3) << "noon " << noon << ", 21:00 " << night;
}

TEST(SimDaylight, SunRisesAndSetsAndDarkensTheScene)
{
	EXPECT_GT(daylightAt(12).sun_elevation_rad, 55 * M_PI / 180);
	EXPECT_GT(daylightAt(9).to_sun[0], 0.0);	 // morning sun in the east
	EXPECT_LT(daylightAt(17).to_sun[0], 0.0);	 // evening sun in the west
	EXPECT_LT(daylightAt(21).sun_elevation_rad, -10 * M_PI / 180);
	EXPECT_GT(daylightAt(21).render_scale, 50.0);
	EXPECT_EQ(daylightAt(12).render_scale, 1.0);
	EXPECT_THROW(daylightAt(24), std::invalid_argument);
}
