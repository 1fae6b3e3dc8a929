/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/NeighbourSweeps.h>

using namespace placerec;

namespace
{
const mrpt::math::TPose3D kSensorOnVehicle(0.6, -0.1, 1.8, 0.05, 0.01, -0.02);

/** The vehicle at time t (odometry and truth alike): 10 m a second along
 * a gentle curve. */
mrpt::math::TPose3D vehicleAt(double t) { return {10 * t, 0.5 * t * t, 0, 0.1 * t, 0, 0}; }

Trajectory odometry(double until_s)
{
	Trajectory o;
	for (double t = 0; t <= until_s + 1e-9; t += 0.1) o.append(t, vehicleAt(t));
	return o;
}

/** World points seen in the sensor frame of the vehicle at time t. */
std::vector<Eigen::Vector3f> seenAt(const std::vector<Eigen::Vector3d>& world, double t)
{
	const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(vehicleAt(t)) + mrpt::poses::CPose3D(kSensorOnVehicle);
	std::vector<Eigen::Vector3f> out;
	for (const auto& p : world)
	{
		double x, y, z;
		sensor.inverseComposePoint(p.x(), p.y(), p.z(), x, y, z);
		out.emplace_back(float(x), float(y), float(z));
	}
	return out;
}

/** A frame at time t; with a sweep of `world` when given. */
SensorFrame frameAt(size_t index, double t, const std::vector<Eigen::Vector3d>* world)
{
	SensorFrame f;
	f.index = index;
	f.timestamp_s = t;
	if (world)
	{
		LidarCloud c;
		c.timestamp_s = t;
		c.sensor_pose_on_vehicle = kSensorOnVehicle;
		c.points_sensor = seenAt(*world, t);
		f.lidar = std::move(c);
	}
	return f;
}

std::vector<Eigen::Vector3d> pointsNear(double x0, int n)
{
	std::vector<Eigen::Vector3d> out;
	for (int i = 0; i < n; i++) out.emplace_back(x0 + 0.7 * i, 5.0 + 0.3 * (i % 7), 0.2 * (i % 5));
	return out;
}

LidarReadingOptions withSweeps(int sweeps, int stride = 1)
{
	LidarReadingOptions o;
	o.local_map_sweeps = sweeps;
	o.local_map_stride = stride;
	o.local_map_icp = false;  // odometry alone: the placements are exact here
	return o;
}

/** The frames pushed through one by one, then the drive ended: every frame
 * handed on, in the order it came out. */
std::vector<SensorFrame> handedOn(
	const LidarReadingOptions& options, std::vector<SensorFrame> frames, const Trajectory& odometry)
{
	NeighbourSweeps sweeps(options);
	std::vector<SensorFrame> out;
	auto sink = [&](SensorFrame& f) { out.push_back(f); };
	for (auto& f : frames) sweeps.push(std::move(f), odometry, sink);
	sweeps.flush(odometry, sink);
	return out;
}
}  // namespace

TEST(NeighbourSweeps, NeighboursLandOnTheWorldPointsTheyMeasured)
{
	const auto a = pointsNear(-5, 20), b = pointsNear(8, 20), c = pointsNear(20, 20);
	const auto out = handedOn(withSweeps(1), {frameAt(0, 0.0, &a), frameAt(1, 1.1, &b), frameAt(2, 2.2, &c)}, odometry(3));
	ASSERT_EQ(out.size(), 3u);
	// The middle sweep's map: the first and the last sweeps' points as the
	// middle vehicle's sensor sees them.
	std::vector<Eigen::Vector3f> expected = seenAt(a, 1.1);
	const auto later = seenAt(c, 1.1);
	expected.insert(expected.end(), later.begin(), later.end());
	const auto& got = out[1].lidar->neighbour_points_sensor;
	ASSERT_EQ(got.size(), expected.size());
	for (size_t i = 0; i < got.size(); i++) EXPECT_LT((got[i] - expected[i]).norm(), 1e-3f) << i;
	EXPECT_EQ(out[0].lidar->neighbour_points_sensor.size(), b.size()) << "the first sweep: the one after only";
	EXPECT_EQ(out[2].lidar->neighbour_points_sensor.size(), b.size()) << "the last sweep: the one before only";
	EXPECT_EQ(out[1].lidar->points_sensor, seenAt(b, 1.1)) << "the sweep itself is untouched";
}

TEST(NeighbourSweeps, FramesComeOutInOrderOnceTheSweepsAfterThemAreRead)
{
	const auto w = pointsNear(0, 10);
	const Trajectory odo = odometry(5);
	NeighbourSweeps sweeps(withSweeps(1));
	std::vector<size_t> out;
	auto sink = [&](SensorFrame& f) { out.push_back(f.index); };
	sweeps.push(frameAt(0, 0.0, &w), odo, sink);
	EXPECT_TRUE(out.empty()) << "sweep 0 waits for the next sweep";
	sweeps.push(frameAt(1, 0.5, nullptr), odo, sink);
	EXPECT_TRUE(out.empty()) << "a camera-only frame waits behind the sweep before it";
	sweeps.push(frameAt(2, 1.0, &w), odo, sink);
	EXPECT_EQ(out, (std::vector<size_t>{0, 1}));
	sweeps.push(frameAt(3, 2.0, &w), odo, sink);
	EXPECT_EQ(out, (std::vector<size_t>{0, 1, 2}));
	sweeps.flush(odo, sink);
	EXPECT_EQ(out, (std::vector<size_t>{0, 1, 2, 3}));
}

TEST(NeighbourSweeps, OffHandsEveryFrameOnAtOnceAlone)
{
	const auto w = pointsNear(0, 10);
	NeighbourSweeps sweeps(withSweeps(0));
	EXPECT_FALSE(sweeps.enabled());
	std::vector<SensorFrame> out;
	sweeps.push(frameAt(0, 0.0, &w), odometry(2), [&](SensorFrame& f) { out.push_back(f); });
	ASSERT_EQ(out.size(), 1u);
	EXPECT_TRUE(out[0].lidar->neighbour_points_sensor.empty());
}

TEST(NeighbourSweeps, StrideSkipsSweepsAndFarOrUnplacedNeighboursAreLeftOut)
{
	const auto w = pointsNear(0, 10), far = pointsNear(0, 3);
	{
		// Stride 2: sweep 2's neighbours are sweeps 0 and 4.
		std::vector<SensorFrame> frames;
		for (size_t i = 0; i < 5; i++) frames.push_back(frameAt(i, 0.5 * double(i), i == 0 || i == 4 ? &far : &w));
		const auto out = handedOn(withSweeps(1, 2), std::move(frames), odometry(5));
		ASSERT_EQ(out.size(), 5u);
		EXPECT_EQ(out[2].lidar->neighbour_points_sensor.size(), 2 * far.size());
		EXPECT_EQ(out[1].lidar->neighbour_points_sensor.size(), w.size()) << "sweep 1: sweep 3 only";
	}
	{
		// Odometry ends at 1.5 s: the sweep at 4.5 s has no pose, and is
		// beyond local_map_max_gap_s (3 s) of the one at 1 s.
		const auto out =
			handedOn(withSweeps(1), {frameAt(0, 0.0, &w), frameAt(1, 1.0, &w), frameAt(2, 4.5, &w)}, odometry(1.5));
		ASSERT_EQ(out.size(), 3u);
		EXPECT_EQ(out[0].lidar->neighbour_points_sensor.size(), w.size());
		EXPECT_EQ(out[1].lidar->neighbour_points_sensor.size(), w.size()) << "sweep 2 has no odometry pose";
		EXPECT_TRUE(out[2].lidar->neighbour_points_sensor.empty());
	}
}
