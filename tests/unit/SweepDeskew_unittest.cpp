/* Multi-sensor place recognition (placerec). */
// Taking the vehicle's motion out of a sweep: against the exact points of a
// moving sensor, and through the simulator's own sweeps and the reader's
// decoding, so that both agree on when each column fires.
#include <gtest/gtest.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/SweepDeskew.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/World.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace placerec;
using mrpt::poses::CPose3D;

namespace
{
/** A vehicle turning at a constant rate while it drives at 10 m/s and
 * climbs: its pose `t` seconds after `start`, on the circle it drives. */
CPose3D screwMotion(const CPose3D& start, double t)
{
	constexpr double kSpeed = 10.0, kYawRate = 0.6, kClimb = 0.3;  // a tight urban turn
	const double radius = kSpeed / kYawRate, yaw = kYawRate * t;
	return start + CPose3D(radius * std::sin(yaw), radius * (1 - std::cos(yaw)), kClimb * t, yaw, 0, 0);
}

const CPose3D kStart(100, -40, 3, 0.4, 0.02, -0.01);
const CPose3D kSensorOnVehicle(0.2, 0, 2.0, 0, 0, 0);
constexpr double kSweepS = 0.1;
constexpr double kMiddleS = 1000.0;

/** An organised sweep of static world points seen from the moving sensor
 * (column c fired at its own instant), and the same points as seen from
 * the sensor at the sweep's middle instant: what deskewing must give. */
struct MovingSweep
{
	LidarCloud cloud;
	std::vector<Eigen::Vector3f> at_middle;
};

MovingSweep movingSweep()
{
	MovingSweep s;
	LidarCloud& c = s.cloud;
	c.rows = 4;
	c.columns = 360;
	c.timestamp_s = kMiddleS;
	c.sweep_duration_s = kSweepS;
	c.sensor_pose_on_vehicle = kSensorOnVehicle.asTPose();
	const CPose3D middle_sensor = screwMotion(kStart, 0) + kSensorOnVehicle;
	std::mt19937 rng(5);
	std::uniform_real_distribution<double> range(3, 60), elevation(-0.3, 0.1);
	for (uint32_t col = 0; col < c.columns; col++)
	{
		const double dt = kSweepS * (double(col) / double(c.columns - 1) - 0.5);
		const CPose3D sensor = screwMotion(kStart, dt) + kSensorOnVehicle;
		for (uint16_t row = 0; row < c.rows; row++)
		{
			const double az = -2 * M_PI * col / c.columns, el = elevation(rng), r = range(rng);
			const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
			                        r * std::sin(el));
			double wx, wy, wz;
			sensor.composePoint(p.x(), p.y(), p.z(), wx, wy, wz);
			double mx, my, mz;
			middle_sensor.inverseComposePoint(wx, wy, wz, mx, my, mz);
			c.points_sensor.emplace_back(p.cast<float>());
			c.ring.push_back(row);
			c.column.push_back(col);
			s.at_middle.emplace_back(float(mx), float(my), float(mz));
		}
	}
	return s;
}

Trajectory sampled(double from_s, double to_s, double rate_hz)
{
	Trajectory t;
	for (double at = from_s; at <= to_s + 1e-9; at += 1.0 / rate_hz)
		t.append(at, screwMotion(kStart, at - kMiddleS).asTPose());
	return t;
}

double worstError(const LidarCloud& cloud, const std::vector<Eigen::Vector3f>& expected)
{
	double worst = 0;
	for (size_t i = 0; i < cloud.size(); i++)
		worst = std::max(worst, double((cloud.points_sensor[i] - expected[i]).norm()));
	return worst;
}
}  // namespace

TEST(SweepDeskew, EveryColumnGoesWhereTheSensorAtTheMiddleSawIt)
{
	MovingSweep s = movingSweep();
	const double before = worstError(s.cloud, s.at_middle);
	// Odometry at 100 Hz around the sweep.
	ASSERT_EQ(deskewSweep(s.cloud, sampled(kMiddleS - 1, kMiddleS + 1, 100)), SweepDeskew::Compensated);
	EXPECT_TRUE(s.cloud.motion_compensated);
	const double after = worstError(s.cloud, s.at_middle);
	std::printf("worst point error: %.3f m as fired, %.4f m deskewed\n", before, after);
	// Half a sweep at 10 m/s and 0.6 rad/s, 60 m out: about 1.4 m.
	EXPECT_GT(before, 0.8);
	// Interpolation between samples 10 ms apart: a millimetre.
	EXPECT_LT(after, 2e-3);
	// A second call does nothing.
	const auto once = s.cloud.points_sensor;
	EXPECT_EQ(deskewSweep(s.cloud, sampled(kMiddleS - 1, kMiddleS + 1, 100)), SweepDeskew::NoFiringTimes);
	EXPECT_EQ(s.cloud.points_sensor, once);
}

TEST(SweepDeskew, OdometryThatStopsAtTheMiddleIsCarriedOnAtItsVelocity)
{
	// The rawlog's odometry of the sweep's second half is not read yet, and
	// the drive's first sweep starts before its odometry: both ends are
	// extrapolated. Odometry at 10 Hz: interpolating across a turn of 16.7 m
	// radius misses the arc by up to 7.5 mm between samples, extrapolating
	// by about as much.
	for (const auto& [from, to] : {std::pair{kMiddleS - 1, kMiddleS}, std::pair{kMiddleS, kMiddleS + 1}})
	{
		MovingSweep s = movingSweep();
		ASSERT_EQ(deskewSweep(s.cloud, sampled(from, to, 10)), SweepDeskew::Compensated);
		const double error = worstError(s.cloud, s.at_middle);
		std::printf("odometry %.0f - %.0f s: worst point error %.4f m\n", from, to, error);
		EXPECT_LT(error, 0.015);
	}
}

TEST(SweepDeskew, SweepsItCannotPlaceAreLeftAsTheyWere)
{
	const MovingSweep original = movingSweep();
	// No odometry, odometry that ends long before, a gap over the sweep.
	Trajectory gap;
	gap.append(kMiddleS - 2, screwMotion(kStart, -2).asTPose());
	gap.append(kMiddleS + 2, screwMotion(kStart, 2).asTPose());
	for (const Trajectory& t : {Trajectory{}, sampled(kMiddleS - 10, kMiddleS - 1, 10), gap})
	{
		MovingSweep s = original;
		EXPECT_EQ(deskewSweep(s.cloud, t), SweepDeskew::MotionUnknown);
		EXPECT_EQ(s.cloud.points_sensor, original.cloud.points_sensor);
		EXPECT_FALSE(s.cloud.motion_compensated);
	}
	// No firing times: a point-cloud file, or a scan without sweepDuration.
	MovingSweep s = original;
	s.cloud.sweep_duration_s = 0;
	EXPECT_EQ(deskewSweep(s.cloud, sampled(kMiddleS - 1, kMiddleS + 1, 100)), SweepDeskew::NoFiringTimes);
	s.cloud.sweep_duration_s = kSweepS;
	s.cloud.column.clear();
	s.cloud.ring.clear();
	EXPECT_EQ(deskewSweep(s.cloud, sampled(kMiddleS - 1, kMiddleS + 1, 100)), SweepDeskew::NoFiringTimes);
	EXPECT_EQ(s.cloud.points_sensor, original.cloud.points_sensor);
}

TEST(SweepDeskew, TheSimulatorsMovingSweepIsFlatAgainOnceDeskewed)
{
	// A wall across the road 20 m ahead of a vehicle driving at it at
	// 10 m/s: fired over 0.1 s, the wall's first columns (facing forward,
	// half a sweep early) see it half a metre further than the last ones.
	sim::World w = sim::generateWorld({sim::Profile::Rural, 4, 3000});
	w.boxes.clear();
	w.cylinders.clear();
	w.spheres.clear();
	w.terrain.waves.clear();
	const double cx = (w.min_x + w.max_x) / 2, cy = (w.min_y + w.max_y) / 2;
	const double wall_x = cx + 20;
	w.boxes.push_back({wall_x + 0.5, cy, 0, 0.5, 30, 10, 0, sim::Material::Facade, {150, 150, 150}, -1});
	sim::LidarSimOptions opts;
	opts.azimuth_resolution_deg = 0.2;
	opts.range_noise_m = 0.005;
	const sim::LidarSimulator lidar(w, opts);
	const auto poseAt = [&](double dt) { return mrpt::math::TPose3D{cx + 10 * dt, cy, 0, 0, 0, 0}; };
	const sim::SimulatedSweep sweep = lidar.sweep(poseAt, 0.1, 3);
	EXPECT_DOUBLE_EQ(sweep.duration_s, 0.1);

	// Through the reader, as a rawlog's scan: stamped with its first column.
	auto obs = sim::rotatingScanObservation(sweep, opts.min_range_m, opts.max_range_m);
	obs->timestamp = mrpt::Clock::fromDouble(kMiddleS - 0.05);
	EXPECT_NEAR(lidarObservationTime(*obs), kMiddleS, 1e-6);
	LidarCloud cloud = *lidarCloudFromObservation(*obs, LidarReadingOptions{});
	EXPECT_NEAR(cloud.timestamp_s, kMiddleS, 1e-6);
	EXPECT_DOUBLE_EQ(cloud.sweep_duration_s, 0.1);

	// The wall's distance from the sensor at the middle instant, of the
	// points on the wall's face.
	const double sensor_x = cx + opts.mount_x_m;
	const auto spread = [&](const LidarCloud& c)
	{
		double lo = 1e9, hi = -1e9;
		size_t n = 0;
		for (const auto& p : c.points_sensor)
			if (std::abs(p.y()) < 25 && p.z() > 0.5 - opts.mount_z_m && p.x() > 15)
			{
				lo = std::min(lo, double(p.x()) - (wall_x - sensor_x));
				hi = std::max(hi, double(p.x()) - (wall_x - sensor_x));
				n++;
			}
		EXPECT_GT(n, 1000u);
		return std::pair{lo, hi};
	};
	const auto [raw_lo, raw_hi] = spread(cloud);
	Trajectory odometry;
	for (int k = -10; k <= 10; k++) odometry.append(kMiddleS + 0.1 * k, poseAt(0.1 * k));
	ASSERT_EQ(deskewSweep(cloud, odometry), SweepDeskew::Compensated);
	const auto [lo, hi] = spread(cloud);
	std::printf("wall offset: %.3f .. %.3f m as fired, %.3f .. %.3f m deskewed\n", raw_lo, raw_hi, lo, hi);
	// The first column, fired 0.05 s early from 0.5 m back, sees the wall
	// 0.5 m further; the last one 0.5 m nearer.
	EXPECT_GT(raw_hi, 0.45);
	EXPECT_LT(raw_lo, -0.45);
	EXPECT_LT(hi, 0.05);
	EXPECT_GT(lo, -0.05);
}

TEST(SweepDeskew, ARotatingScansSweepDurationMustMakeSense)
{
	auto obs = mrpt::obs::CObservationRotatingScan::Create();
	obs->timestamp = mrpt::Clock::fromDouble(50.0);
	EXPECT_NEAR(lidarObservationTime(*obs), 50.0, 1e-6);  // none: its timestamp
	obs->sweepDuration = 0.2;
	EXPECT_NEAR(lidarObservationTime(*obs), 50.1, 1e-6);
	for (double bad : {-0.1, std::nan(""), 11.0, HUGE_VAL})
	{
		obs->sweepDuration = bad;
		EXPECT_THROW(lidarObservationTime(*obs), std::runtime_error) << bad;
	}
}
