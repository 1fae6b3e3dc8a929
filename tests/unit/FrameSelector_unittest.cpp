/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/FrameSelector.h>

#include <algorithm>
#include <cmath>
#include <functional>

using namespace placerec;

namespace
{
/** Odometry at 10 Hz of a vehicle whose position at time t is `at(t)`. */
Trajectory odometryOf(const std::function<mrpt::math::TPose3D(double)>& at, double until_s)
{
	Trajectory o;
	for (int k = 0; k * 0.1 <= until_s + 1e-9; k++) o.append(k * 0.1, at(k * 0.1));
	return o;
}

/** The indices, among frames at 10 Hz over `until_s`, that the selector takes. */
std::vector<int> taken(const FrameGroupingOptions& options, const Trajectory& odometry, double until_s,
					   size_t* without_odometry = nullptr)
{
	FrameSelector selector(options);
	std::vector<int> out;
	for (int k = 0; k * 0.1 <= until_s + 1e-9; k++)
	{
		SensorFrame f;
		f.timestamp_s = k * 0.1;
		if (selector.take(f, odometry)) out.push_back(k);
	}
	if (without_odometry) *without_odometry = selector.takenWithoutOdometry();
	return out;
}

mrpt::math::TPose3D straightAt8(double t) { return {8 * t, 0, 0, 0, 0, 0}; }
}  // namespace

TEST(FrameSelector, TakesEveryFrameByDefault)
{
	const FrameGroupingOptions o;
	EXPECT_FALSE(FrameSelector(o).selecting());
	EXPECT_EQ(taken(o, odometryOf(straightAt8, 2), 2).size(), 21u);
}

TEST(FrameSelector, SpacingCountsTheDistanceDriven)
{
	FrameGroupingOptions o;
	o.min_spacing_m = 5;  // 0.8 m a frame: the 7th after each taken one (5.6 m)
	const auto k = taken(o, odometryOf(straightAt8, 3), 3);
	EXPECT_EQ(k, (std::vector<int>{0, 7, 14, 21, 28}));
}

TEST(FrameSelector, ACurveCountsItsLengthNotItsChord)
{
	// A circle of 40 m at 10 m/s: 1 m between frames; after 30 m of arc the
	// chord back to the first frame is about 9 m.
	const double r = 40 / (2 * M_PI);
	auto circle = [r](double t) {
		const double a = 10 * t / r;
		return mrpt::math::TPose3D(r * std::sin(a), r * (1 - std::cos(a)), 0, a, 0, 0);
	};
	FrameGroupingOptions o;
	o.min_spacing_m = 29.5;	 // the polygon of 1 m chords is a little shorter than its arc
	const auto k = taken(o, odometryOf(circle, 4), 4);
	ASSERT_GE(k.size(), 2u);
	EXPECT_EQ(k[1], 30);
}

TEST(FrameSelector, IntervalAloneTakesByTime)
{
	FrameGroupingOptions o;
	o.min_interval_s = 0.45;
	EXPECT_EQ(taken(o, Trajectory{}, 2), (std::vector<int>{0, 5, 10, 15, 20}));
}

TEST(FrameSelector, AStandingVehicleGivesNoNewFrames)
{
	// Drives 2 s, stands 3 s at a light, drives on: with a spacing and an
	// interval, time alone takes nothing while it stands.
	auto stop_and_go = [](double t) {
		const double x = t < 2 ? 8 * t : t < 5 ? 16 : 16 + 8 * (t - 5);
		return mrpt::math::TPose3D(x, 0, 0, 0, 0, 0);
	};
	FrameGroupingOptions o;
	o.min_spacing_m = 3.9;	// every 5th frame while it drives
	o.min_interval_s = 0.2;
	const auto k = taken(o, odometryOf(stop_and_go, 7), 7);
	for (int i : k) EXPECT_FALSE(i > 20 && i <= 50) << "frame " << i << " taken while standing";
	EXPECT_EQ(k, (std::vector<int>{0, 5, 10, 15, 20, 55, 60, 65, 70}));
}

TEST(FrameSelector, FramesWithoutOdometryAreTakenAndCounted)
{
	// Odometry for the first second only.
	FrameGroupingOptions o;
	o.min_spacing_m = 5;
	size_t without = 0;
	const auto k = taken(o, odometryOf(straightAt8, 1), 3, &without);
	// Frames 0 and 7 by spacing; then the odometry's last pose stands in
	// for up to 1 s (nothing moves), and past that every frame is taken
	// and counted.
	ASSERT_GE(k.size(), 12u);
	EXPECT_EQ(k[0], 0);
	EXPECT_EQ(k[1], 7);
	for (int i = 21; i <= 30; i++) EXPECT_NE(std::find(k.begin(), k.end(), i), k.end()) << i;
	EXPECT_EQ(without, k.size() - 2);
}
