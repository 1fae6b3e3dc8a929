/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/Lie/SO.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

TEST(TumFile, WritesTheTumLayoutExactly)
{
	Trajectory t;
	t.append(1.5, mrpt::math::TPose3D(1, 2, 3, 0, 0, 0));
	t.append(2.0, mrpt::math::TPose3D(0, 0, 0, M_PI / 2, 0, 0));
	TempDir dir;
	writeTumTrajectory(dir.file("t.txt"), t);
	// Golden text: `timestamp x y z qx qy qz qw`, the layout evo reads.
	EXPECT_EQ(
		readFile(dir.file("t.txt")),
		"# timestamp x y z qx qy qz qw\n"
		"1.500000000 1.000000 2.000000 3.000000 0.000000000 0.000000000 0.000000000 1.000000000\n"
		"2.000000000 0.000000 0.000000 0.000000 0.000000000 0.000000000 0.707106781 0.707106781\n");
}

TEST(TumFile, RoundTripKeepsPoses)
{
	Trajectory t;
	for (int i = 0; i < 20; i++)
		t.append(100 + i * 0.1, mrpt::math::TPose3D(i * 0.7, -i * 0.2, 0.01 * i, 0.3 * i - 2, 0.05, -0.02 * i));
	TempDir dir;
	writeTumTrajectory(dir.file("t.txt"), t);
	const Trajectory back = readTumTrajectory(dir.file("t.txt"));
	ASSERT_EQ(back.size(), t.size());
	for (size_t i = 0; i < t.size(); i++)
	{
		EXPECT_NEAR(back.poses()[i].timestamp_s, t.poses()[i].timestamp_s, 1e-9);
		const auto d = mrpt::poses::CPose3D(back.poses()[i].pose) - mrpt::poses::CPose3D(t.poses()[i].pose);
		EXPECT_LT(d.translation().norm(), 2e-6);
		EXPECT_LT(mrpt::poses::Lie::SO<3>::log(d.getRotationMatrix()).norm(), 1e-8);
	}
}

TEST(TumFile, BadLinesAreErrorsWithTheLineNumber)
{
	TempDir dir;
	writeFile(dir.file("a.txt"), "# header\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
	try
	{
		readTumTrajectory(dir.file("a.txt"));
		FAIL();
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find(dir.file("a.txt") + ": line 3"), std::string::npos) << e.what();
	}
	writeFile(dir.file("b.txt"), "1 0 0 0 0 0 0 2\n");
	EXPECT_THROW(readTumTrajectory(dir.file("b.txt")), InputError);
	writeFile(dir.file("c.txt"), "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
	EXPECT_THROW(readTumTrajectory(dir.file("c.txt")), InputError);
	EXPECT_THROW(readTumTrajectory(dir.file("missing.txt")), InputError);
}

TEST(Trajectory, InterpolatesPositionAndRotation)
{
	Trajectory t;
	t.append(0, mrpt::math::TPose3D(0, 0, 0, 0, 0, 0));
	t.append(2, mrpt::math::TPose3D(2, 4, 0, M_PI / 2, 0, 0));
	const auto mid = t.interpolate(1.0);
	ASSERT_TRUE(mid);
	EXPECT_NEAR(mid->x, 1, 1e-12);
	EXPECT_NEAR(mid->y, 2, 1e-12);
	EXPECT_NEAR(mid->yaw, M_PI / 4, 1e-9);
	EXPECT_FALSE(t.interpolate(-0.1));
	EXPECT_FALSE(t.interpolate(2.1));
	EXPECT_FALSE(t.interpolate(1.0, 1.5)) << "gap of 2 s exceeds the limit";
	EXPECT_NEAR(t.interpolate(2.0)->x, 2, 1e-12);
	EXPECT_THROW(t.append(1.0, {}), std::invalid_argument);
}

// Times written with six decimals (frames.csv) still find a trajectory
// sampled once a frame, even where the samples are further apart than the
// interpolation's gap limit.
TEST(Trajectory, ATimeRoundedToAMicrosecondIsItsSample)
{
	Trajectory t;
	t.append(1782043200.0, mrpt::math::TPose3D(0, 0, 0, 0, 0, 0));
	t.append(1782043201.111111164, mrpt::math::TPose3D(11.1, 0, 0, 0, 0, 0));
	const auto p = t.interpolate(1782043201.111111, 1.0);
	ASSERT_TRUE(p);
	EXPECT_DOUBLE_EQ(p->x, 11.1);
	EXPECT_TRUE(t.interpolate(1782043201.1111115, 1.0)) << "just after the last sample";
	EXPECT_FALSE(t.interpolate(1782043200.5, 1.0)) << "between samples 1.1 s apart";
}

// Odometry a little behind or ahead of the sensors: a time just outside the
// span takes the end's pose; inside, poseNear is interpolate.
TEST(Trajectory, PoseNearTakesTheEndsPoseJustOutsideTheSpan)
{
	Trajectory t;
	t.append(10, mrpt::math::TPose3D(1, 0, 0, 0, 0, 0));
	t.append(11, mrpt::math::TPose3D(3, 0, 0, 0, 0, 0));
	EXPECT_NEAR(t.poseNear(10.5, 1.0)->x, 2, 1e-12);
	EXPECT_NEAR(t.poseNear(9.2, 1.0)->x, 1, 1e-12) << "before the first sample";
	EXPECT_NEAR(t.poseNear(11.9, 1.0)->x, 3, 1e-12) << "after the last sample";
	EXPECT_FALSE(t.poseNear(8.9, 1.0)) << "over a second before";
	EXPECT_FALSE(t.poseNear(12.1, 1.0)) << "over a second after";
	EXPECT_FALSE(t.poseNear(10.5, 0.5)) << "samples further apart than the gap limit";
	EXPECT_FALSE(Trajectory().poseNear(0, 1.0));
}
