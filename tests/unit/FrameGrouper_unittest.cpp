/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/core/FrameGrouper.h>

using namespace placerec;

namespace
{
struct Obs
{
	SensorKind kind;
	double t;
};

std::vector<FrameSlots> groupAll(const std::vector<Obs>& stream, double tol)
{
	FrameGrouper g(tol);
	std::vector<FrameSlots> out;
	for (size_t i = 0; i < stream.size(); i++)
	{
		auto f = g.push(stream[i].kind, stream[i].t, i);
		out.insert(out.end(), f.begin(), f.end());
	}
	auto f = g.flush();
	out.insert(out.end(), f.begin(), f.end());
	return out;
}
constexpr auto L = SensorKind::Lidar;
constexpr auto C = SensorKind::Camera;
}  // namespace

TEST(FrameGrouper, PairsObservationsWithinToleranceAndKeepsSinglesAlone)
{
	// 10 Hz lidar, cameras 20 ms late, one camera missing, one extra.
	const auto frames = groupAll(
		{{L, 0.0}, {C, 0.02}, {L, 0.1}, {L, 0.2}, {C, 0.22}, {C, 0.5}}, 0.05);
	ASSERT_EQ(frames.size(), 4u);
	EXPECT_EQ(frames[0].lidar, 0u);
	EXPECT_EQ(frames[0].camera, 1u);
	EXPECT_DOUBLE_EQ(frames[0].timestamp_s, 0.0);
	EXPECT_EQ(frames[1].lidar, 2u);
	EXPECT_FALSE(frames[1].camera);
	EXPECT_EQ(frames[2].lidar, 3u);
	EXPECT_EQ(frames[2].camera, 4u);
	EXPECT_FALSE(frames[3].lidar);
	EXPECT_EQ(frames[3].camera, 5u);
	EXPECT_DOUBLE_EQ(frames[3].timestamp_s, 0.5);
}

TEST(FrameGrouper, ChoosesTheNearestPartner)
{
	// The lidar is closer to the second camera: that pair wins, the first
	// camera stands alone.
	const auto frames = groupAll({{C, 1.00}, {L, 1.03}, {C, 1.035}}, 0.05);
	ASSERT_EQ(frames.size(), 2u);
	EXPECT_EQ(frames[0].camera, 0u);
	EXPECT_FALSE(frames[0].lidar);
	EXPECT_EQ(frames[1].lidar, 1u);
	EXPECT_EQ(frames[1].camera, 2u);
}

TEST(FrameGrouper, ToleratesJitterInArrivalOrder)
{
	// The camera thread wrote its record before the older lidar one.
	const auto frames = groupAll({{C, 0.52}, {L, 0.50}, {L, 0.60}}, 0.05);
	ASSERT_EQ(frames.size(), 2u);
	EXPECT_EQ(frames[0].lidar, 1u);
	EXPECT_EQ(frames[0].camera, 0u);
	EXPECT_DOUBLE_EQ(frames[0].timestamp_s, 0.50);
	EXPECT_EQ(frames[1].lidar, 2u);
}

TEST(FrameGrouper, FramesComeOutInTimeOrderAndUseEveryObservationOnce)
{
	std::vector<Obs> stream;
	for (int i = 0; i < 200; i++)
	{
		stream.push_back({L, i * 0.1});
		if (i % 3 != 0) stream.push_back({C, i * 0.1 + 0.01 * (i % 5)});
	}
	const auto frames = groupAll(stream, 0.045);
	std::vector<int> used(stream.size(), 0);
	double last = -1;
	for (const auto& f : frames)
	{
		EXPECT_GE(f.timestamp_s, last);
		last = f.timestamp_s;
		if (f.lidar) used[*f.lidar]++;
		if (f.camera) used[*f.camera]++;
		if (f.lidar && f.camera)
			EXPECT_LE(std::abs(stream[*f.lidar].t - stream[*f.camera].t), 0.045);
	}
	for (int u : used) EXPECT_EQ(u, 1);
	EXPECT_EQ(frames.size(), 200u);  // every lidar has its own frame
}

TEST(FrameGrouper, AnotherRecordLaterInTheLogSettlesFramesAsAnObservationWould)
{
	// Odometry at 0.15 s: the pair at 0.0 s cannot change any more (nothing
	// older than 0.15 - 2 x 0.05 s can still come); the lidar at 0.09 s can.
	FrameGrouper g(0.05);
	EXPECT_TRUE(g.push(L, 0.0, 0).empty());
	EXPECT_TRUE(g.push(C, 0.02, 1).empty());
	EXPECT_TRUE(g.push(L, 0.09, 2).empty());
	EXPECT_TRUE(g.advanceTo(0.09).empty()) << "0.0 s is within 2 x 0.05 s of 0.09 s";
	const auto settled = g.advanceTo(0.15);
	ASSERT_EQ(settled.size(), 1u);
	EXPECT_EQ(settled[0].lidar, 0u);
	EXPECT_EQ(settled[0].camera, 1u);
	const auto rest = g.flush();
	ASSERT_EQ(rest.size(), 1u);
	EXPECT_EQ(rest[0].lidar, 2u);
	EXPECT_FALSE(rest[0].camera);
}
