/* Multi-sensor place recognition (placerec). */
// AND / OR fusion of the two streams' verified loops.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/LoopDetector.h>

using namespace placerec;

namespace
{
StreamFrameResult streamLoop(
	const std::string& stream, size_t match, double p, bool accepted, const mrpt::math::TPose3D& T = {})
{
	StreamFrameResult s;
	s.stream = stream;
	s.has_sensor = true;
	StreamLoop l;
	l.query_frame = 50;
	l.match_frame = match;
	l.probability = p;
	l.verification.accepted = accepted;
	l.verification.T_match_query = T;
	l.verification.information.setIdentity();
	l.verification.inliers = 20;
	s.loop = l;
	return s;
}

LoopDetectionOptions fusion(const std::string& f)
{
	LoopDetectionOptions o;
	o.fusion = f;
	o.and_frame_tolerance = 2;
	return o;
}
}  // namespace

TEST(LoopFusion, OrTakesEitherStreamAndTheMoreProbableOfTwo)
{
	const mrpt::math::TPose3D Tv(1, 0, 0, 0, 0, 0), Tl(2, 0, 0, 0, 0, 0);
	auto only_lidar = fuseStreamLoops({streamLoop("video", 10, 0.999, false), streamLoop("lidar", 11, 0.995, true, Tl)},
									  fusion("or"));
	ASSERT_TRUE(only_lidar);
	EXPECT_EQ(only_lidar->streams, "lidar");
	EXPECT_EQ(only_lidar->match_frame, 11u);
	auto both = fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 11, 0.995, true, Tl)},
								fusion("or"));
	ASSERT_TRUE(both);
	EXPECT_EQ(both->streams, "video");
	EXPECT_DOUBLE_EQ(both->T_match_query.x, 1.0);
	EXPECT_FALSE(fuseStreamLoops({streamLoop("video", 10, 0.999, false), StreamFrameResult{}}, fusion("or")));
}

TEST(LoopFusion, AndNeedsBothStreamsAtTheSamePlaceAndAveragesTheTransforms)
{
	const mrpt::math::TPose3D Tv(1, 0, 0.2, 0.1, 0, 0), Tl(2, 1, 0, 0.3, 0, 0);
	auto f = fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 12, 0.995, true, Tl)},
							 fusion("and"));
	ASSERT_TRUE(f);
	EXPECT_EQ(f->streams, "video+lidar");
	EXPECT_EQ(f->match_frame, 10u) << "the more probable stream's match";
	EXPECT_NEAR(f->T_match_query.x, 1.5, 1e-9);
	EXPECT_NEAR(f->T_match_query.y, 0.5, 1e-9);
	EXPECT_NEAR(f->T_match_query.z, 0.1, 1e-9);
	EXPECT_NEAR(f->T_match_query.yaw, 0.2, 1e-9) << "halfway along the arc";
	EXPECT_NEAR(f->probability, 0.995, 1e-12);
	EXPECT_DOUBLE_EQ(f->information(0, 0), 2.0) << "both streams' information";
	EXPECT_EQ(f->inliers, 40u);
	EXPECT_FALSE(fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 13, 0.995, true, Tl)},
								 fusion("and")))
		<< "3 frames apart, the tolerance is 2";
	EXPECT_FALSE(fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 10, 0.995, false)},
								 fusion("and")));
}

TEST(LoopFusion, SingleStreamModesIgnoreTheOther)
{
	const auto v = streamLoop("video", 10, 0.999, true), l = streamLoop("lidar", 11, 0.995, true);
	EXPECT_EQ(fuseStreamLoops({v, l}, fusion("lidar"))->match_frame, 11u);
	EXPECT_EQ(fuseStreamLoops({v, l}, fusion("video"))->match_frame, 10u);
	EXPECT_FALSE(fuseStreamLoops({v}, fusion("lidar")));
}
