/* Multi-sensor place recognition (placerec). */
// AND / OR fusion of the two streams' verified loops.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/LoopDetector.h>

using namespace placerec;

namespace
{
StreamFrameResult streamLoop(
	const std::string& stream, size_t match, double p, bool accepted, const mrpt::math::TPose3D& T = {},
	ScanCheck scan = ScanCheck::NotRun)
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
	l.scan = scan;
	s.loop = l;
	return s;
}

LoopDetectionOptions fusion(const std::string& f)
{
	LoopDetectionOptions o;
	o.fusion = f;
	o.and_max_distance_m = 3.0;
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

TEST(LoopFusion, AndNeedsBothStreamsAtOnePlaceByTheirTransformsAndHandsOnOneEstimate)
{
	// Match frames 10 and 12 of one street: the query 1 m and 2.5 m ahead
	// of them, 1.5 m apart.
	const mrpt::math::TPose3D Tv(1, 0, 0, 0.02, 0, 0), Tl(2.5, 0.1, 0, 0.03, 0, 0);
	auto f = fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 12, 0.995, true, Tl)},
							 fusion("and"));
	ASSERT_TRUE(f);
	EXPECT_EQ(f->streams, "video+lidar");
	EXPECT_EQ(f->match_frame, 10u) << "the more probable stream's match";
	EXPECT_DOUBLE_EQ(f->T_match_query.x, 1.0) << "its transform, not an average to two frames";
	EXPECT_NEAR(f->probability, 0.995, 1e-12);
	EXPECT_DOUBLE_EQ(f->information(0, 0), 1.0) << "one estimate's information, not both streams' added";
	EXPECT_EQ(f->inliers, 40u);

	// The lidar loop scan-refined: its estimate is handed on.
	auto refined = fuseStreamLoops(
		{streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 12, 0.995, true, Tl, ScanCheck::Refined)},
		fusion("and"));
	ASSERT_TRUE(refined);
	EXPECT_EQ(refined->match_frame, 12u);
	EXPECT_EQ(refined->scan, ScanCheck::Refined);

	// Match frames a street apart (the query 1 m ahead of one, 9 m behind the
	// other): 10 m, not one place, whatever their frame numbers.
	const mrpt::math::TPose3D far(-9, 0, 0, 0, 0, 0);
	EXPECT_FALSE(fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 11, 0.995, true, far)},
								 fusion("and")));
	// The same match frame, transforms 4 m apart: the streams disagree.
	EXPECT_FALSE(fuseStreamLoops(
		{streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 10, 0.995, true, {5, 0, 0, 0.02, 0, 0})},
		fusion("and")));
	EXPECT_FALSE(fuseStreamLoops({streamLoop("video", 10, 0.999, true, Tv), streamLoop("lidar", 10, 0.995, false)},
								 fusion("and")));
}

TEST(LoopFusion, AVideoLoopTheScansContradictIsLeftOutOfTheFusionOnly)
{
	const auto contradicted = streamLoop("video", 10, 0.999, true, {}, ScanCheck::NoOverlap);
	const auto lidar = streamLoop("lidar", 11, 0.995, true, {}, ScanCheck::Refined);
	EXPECT_FALSE(fuseStreamLoops({contradicted, StreamFrameResult{}}, fusion("or")));
	EXPECT_EQ(fuseStreamLoops({contradicted, lidar}, fusion("or"))->streams, "lidar");
	EXPECT_TRUE(fuseStreamLoops({contradicted}, fusion("video"))) << "the video stream's own decision stands";
	auto unchecked = fusion("or");
	unchecked.fused_scan_check = false;
	EXPECT_EQ(fuseStreamLoops({contradicted, lidar}, unchecked)->streams, "video");
	for (const ScanCheck kept : {ScanCheck::NotRun, ScanCheck::Degenerate, ScanCheck::Refined})
		EXPECT_TRUE(fuseStreamLoops({streamLoop("video", 10, 0.999, true, {}, kept)}, fusion("or")))
			<< "scans that cannot tell do not contradict: " << scanCheckName(kept);
}

TEST(LoopFusion, HypothesesAreTheBestCandidatesAboveTheFloorThatReachTheThresholdTogether)
{
	FabMapQuery q;
	q.candidates = {{3, 0.6, 0}, {4, 0.395, 0}, {9, 0.004, 0}, {1, 0.001, 0}};
	const LoopHypothesisRule rule{0.99, 0.01, 5};
	const auto h = rule.hypotheses(q);
	ASSERT_EQ(h.size(), 2u) << "0.004 is under the floor";
	EXPECT_EQ(h[0].place, 3u);
	EXPECT_NEAR(LoopHypothesisRule::mass(h), 0.995, 1e-12);
	EXPECT_TRUE((LoopHypothesisRule{0.999, 0.01, 5}).hypotheses(q).empty()) << "0.995 < 0.999";
	EXPECT_TRUE((LoopHypothesisRule{0.99, 0.01, 1}).hypotheses(q).empty()) << "the best alone has 0.6";
	EXPECT_TRUE((LoopHypothesisRule{0.99, 0.99, 1}).hypotheses(q).empty()) << "FAB-MAP's best-candidate rule";
	q.candidates[0].probability = 0.995;
	const auto single = (LoopHypothesisRule{0.99, 0.99, 1}).hypotheses(q);
	ASSERT_EQ(single.size(), 1u);
	EXPECT_EQ(single[0].place, 3u);
	EXPECT_TRUE((LoopHypothesisRule{}).hypotheses(FabMapQuery{}).empty());
}

TEST(LoopFusion, SingleStreamModesIgnoreTheOther)
{
	const auto v = streamLoop("video", 10, 0.999, true), l = streamLoop("lidar", 11, 0.995, true);
	EXPECT_EQ(fuseStreamLoops({v, l}, fusion("lidar"))->match_frame, 11u);
	EXPECT_EQ(fuseStreamLoops({v, l}, fusion("video"))->match_frame, 10u);
	EXPECT_FALSE(fuseStreamLoops({v}, fusion("lidar")));
}
