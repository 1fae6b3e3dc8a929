/* Multi-sensor place recognition (placerec). */
// The evaluator on a hand-made run with known answers: an out-and-back
// drive of ten frames 10 s and 20 m apart, frames 5-9 driven back along
// frames 4-0 (1 m to the side), so frames 6-9 have a revisit outside the
// 30 s exclusion window and frame 5 does not.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/eval/Evaluation.h>
#include <placerec/io/InputError.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "TestData.h"

using namespace placerec;

namespace
{
mrpt::math::TPose3D truePose(size_t frame)
{
	if (frame < 5) return {20.0 * double(frame), 0, 0, 0, 0, 0};
	return {81.0 - 20.0 * double(frame - 5), 1, 0, M_PI, 0, 0};
}

Trajectory groundTruth()
{
	Trajectory t;
	for (size_t f = 0; f < 10; f++)
	{
		t.append(10.0 * double(f) - 0.4, truePose(f));
		t.append(10.0 * double(f) + 0.4, truePose(f));
	}
	return t;
}

/** A loops.csv row; `offset_m` spoils the true transform along x. */
std::string loopRow(size_t q, size_t m, const char* stream, double p, bool accepted, double offset_m = 0)
{
	const mrpt::math::TPose3D T = (mrpt::poses::CPose3D(truePose(q)) - mrpt::poses::CPose3D(truePose(m))).asTPose();
	char row[256];
	std::snprintf(row, sizeof row, "%zu,%zu,%.3f,%.3f,%s,%.9g,20,%d,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,1,1,refined\n", q, m,
				  10.0 * double(q), 10.0 * double(m), stream, p, accepted ? 1 : 0, accepted ? "" : "too few inliers",
				  T.x + offset_m, T.y, T.z, T.roll * 180 / M_PI, T.pitch * 180 / M_PI, T.yaw * 180 / M_PI);
	return row;
}

std::string candidateRow(size_t q, int rank, size_t m, double p)
{
	char row[200];
	if (rank == 0)
		std::snprintf(row, sizeof row, "video,%zu,%.6f,added,%zu,0.99,0,,,,,0\n", q, 10.0 * double(q), q);
	else
		std::snprintf(row, sizeof row, "video,%zu,%.6f,added,%zu,0.01,%d,%zu,%zu,%.9g,-3.5,0\n", q, 10.0 * double(q), q, rank,
					  m, m, p);
	return row;
}

const std::string kLoopsHeader = std::string(kLoopsCsvHeader) + "\n";

/** The hand-made run folder. */
void writeRun(const test::TempDir& dir)
{
	std::string frames = "frame,timestamp_s,lidar_points,lidar_model,stereo_image,odom_x,odom_y,odom_z,gt_x,gt_y,gt_z\n";
	for (size_t f = 0; f < 10; f++) frames += std::to_string(f) + "," + std::to_string(10.0 * double(f)) + ",1000,HDL-64E,1,,,,,,\n";
	test::writeFile(dir.file("frames.csv"), frames);
	std::string loops = kLoopsHeader;
	loops += loopRow(5, 4, "video", 0.999, true);  // true, inside the exclusion window
	loops += loopRow(6, 3, "video", 0.999, true);  // true, reverse
	loops += loopRow(6, 3, "lidar", 0.995, true);  // true, reverse
	loops += loopRow(6, 3, "fused", 0.999, true);
	loops += loopRow(7, 0, "video", 0.9999, true);  // false: 41 m apart
	loops += loopRow(7, 2, "lidar", 0.95, true);	// true, below the table's threshold
	loops += loopRow(8, 1, "lidar", 0.999, true, 3.0);	// true place, transform 3 m off
	loops += loopRow(9, 0, "lidar", 0.999, false);	// rejected: a missed revisit
	test::writeFile(dir.file("loops.csv"), loops);
	std::string candidates =
		"stream,frame,timestamp_s,update,place,new_place_probability,rank,candidate_place,candidate_frame,probability,"
		"log_likelihood,tentative_loop\n";
	candidates += candidateRow(0, 0, 0, 0);
	candidates += candidateRow(5, 1, 4, 0.999) + candidateRow(5, 2, 0, 0.0005);
	candidates += candidateRow(6, 1, 3, 0.999);
	candidates += candidateRow(7, 1, 0, 0.9999) + candidateRow(7, 2, 2, 0.00005);
	candidates += candidateRow(8, 1, 1, 0.7);
	candidates += candidateRow(9, 1, 0, 0.3);
	test::writeFile(dir.file("candidates.csv"), candidates);
	test::writeFile(dir.file("report.json"), "{\n  \"rawlog\": \"/data/a \\\"b\\\".rawlog\",\n  \"ground_truth\": \"\"\n}\n");
}

Evaluation evaluateHandMadeRun()
{
	const test::TempDir dir;
	writeRun(dir);
	EvaluationOptions options;
	options.loop_threshold = 0.99;	// the hand-made run's loops straddle it
	return evaluateRun(readRunFolder(dir.path()), groundTruth(), options);
}

const CurvePoint& point(const PrCurve& c, double threshold)
{
	for (const auto& p : c.points)
		if (std::abs(p.threshold - threshold) < 1e-12) return p;
	throw std::runtime_error(c.name + ": no point at " + std::to_string(threshold));
}

const PrCurve& curve(const Evaluation& e, const std::string& name)
{
	for (const auto& c : e.curves)
		if (c.name == name) return c;
	throw std::runtime_error("no curve " + name);
}
}  // namespace

TEST(Evaluation, RevisitsHonourTheExclusionWindow)
{
	const Evaluation e = evaluateHandMadeRun();
	EXPECT_EQ(e.revisit_queries, (std::vector<size_t>{6, 7, 8, 9}));
	EXPECT_EQ(e.missedRevisits(), (std::vector<size_t>{7, 9})) << "7 has only a false loop, 9 was rejected";
}

TEST(Evaluation, EachColumnCountsTrueFalseAndWrongTransformLoops)
{
	const Evaluation e = evaluateHandMadeRun();
	const auto* video = e.column("video");
	const auto* lidar = e.column("lidar");
	const auto* orc = e.column("OR");
	const auto* andc = e.column("AND");
	const auto* run = e.column("run");
	ASSERT_TRUE(video && lidar && orc && andc && run);

	EXPECT_EQ(video->true_positives, 2u);
	EXPECT_EQ(video->false_positives, 1u);
	EXPECT_EQ(video->correct_transforms, 2u);
	EXPECT_EQ(video->recalled_queries, 1u) << "frame 5's true loop is inside the window: not a recall";
	EXPECT_DOUBLE_EQ(video->recall(), 0.25);
	EXPECT_DOUBLE_EQ(video->precision(), 2.0 / 3.0);

	EXPECT_EQ(lidar->true_positives, 2u) << "the 0.95 loop is below the table's 0.99";
	EXPECT_EQ(lidar->false_positives, 0u);
	EXPECT_EQ(lidar->correct_transforms, 1u);
	EXPECT_EQ(lidar->wrong_transforms, 1u);
	EXPECT_EQ(lidar->reverse_true_positives, 2u);
	EXPECT_DOUBLE_EQ(lidar->recall(), 0.5);
	for (const auto& l : lidar->loops)
		if (l.query_frame == 8) EXPECT_NEAR(l.translation_error_m, 3.0, 1e-4);

	EXPECT_EQ(orc->true_positives, 3u);
	EXPECT_EQ(orc->false_positives, 1u);
	EXPECT_DOUBLE_EQ(orc->recall(), 0.5);
	EXPECT_EQ(andc->true_positives, 1u) << "both streams only at frame 6";
	EXPECT_EQ(andc->false_positives, 0u);
	EXPECT_DOUBLE_EQ(andc->recall(), 0.25);
	EXPECT_EQ(run->true_positives, 1u);
}

TEST(Evaluation, CurvesStepAtEachDistinctProbability)
{
	const Evaluation e = evaluateHandMadeRun();
	const PrCurve& fabmap = curve(e, "video, FAB-MAP only");
	ASSERT_EQ(fabmap.points.size(), 4u);
	EXPECT_EQ(point(fabmap, 0.9999).positives, 1u);
	EXPECT_EQ(point(fabmap, 0.9999).true_positives, 0u);
	EXPECT_EQ(point(fabmap, 0.999).positives, 3u);
	EXPECT_DOUBLE_EQ(point(fabmap, 0.999).recall, 0.25);
	EXPECT_DOUBLE_EQ(point(fabmap, 0.7).recall, 0.5);
	EXPECT_DOUBLE_EQ(point(fabmap, 0.3).recall, 0.75);
	EXPECT_DOUBLE_EQ(point(fabmap, 0.3).precision, 0.8);
	EXPECT_DOUBLE_EQ(fabmap.recallAtFullPrecision(), 0.0);

	const PrCurve& video = curve(e, "video, verified");
	ASSERT_EQ(video.points.size(), 2u);
	EXPECT_NEAR(video.maxF1(), 4.0 / 11.0, 1e-12);

	const PrCurve& lidar = curve(e, "lidar, verified");
	ASSERT_EQ(lidar.points.size(), 3u);
	EXPECT_DOUBLE_EQ(point(lidar, 0.95).recall, 0.75);
	EXPECT_DOUBLE_EQ(lidar.recallAtFullPrecision(), 0.75);

	const PrCurve& orc = curve(e, "OR, verified");
	EXPECT_EQ(point(orc, 0.999).true_positives, 3u);
	EXPECT_DOUBLE_EQ(point(orc, 0.999).recall, 0.5);
	const PrCurve& andc = curve(e, "AND, verified");
	ASSERT_EQ(andc.points.size(), 1u) << "frame 7: the streams' matches are 40 m apart, not one place";
	EXPECT_EQ(point(andc, 0.995).positives, 1u);
	EXPECT_EQ(point(andc, 0.995).true_positives, 1u);
}

TEST(RunFolder, ReadsTheReportAndRefusesWhatIsNotARun)
{
	const test::TempDir dir;
	writeRun(dir);
	const RunFolder run = readRunFolder(dir.path());
	EXPECT_EQ(run.frames.size(), 10u);
	EXPECT_EQ(run.loops.size(), 8u);
	EXPECT_EQ(run.rawlog, "/data/a \"b\".rawlog");
	EXPECT_EQ(run.streams(), (std::vector<std::string>{"video", "lidar"}));

	auto message = [](const std::string& d) {
		try
		{
			readRunFolder(d);
		}
		catch (const InputError& e)
		{
			return std::string(e.what());
		}
		return std::string("no error");
	};
	const test::TempDir empty;
	EXPECT_NE(message(empty.path()).find("is not an output folder of placerec-detect"), std::string::npos);
	EXPECT_NE(message(empty.file("nothing")).find("is not a folder"), std::string::npos);

	const std::string loops = test::readFile(dir.file("loops.csv"));
	test::writeFile(dir.file("loops.csv"), loops.substr(0, loops.size() - 40));
	const std::string truncated = message(dir.path());
	EXPECT_NE(truncated.find("loops.csv: line 9: has"), std::string::npos) << truncated;

	test::writeFile(dir.file("loops.csv"), "frame,x\n");
	EXPECT_NE(message(dir.path()).find("loops.csv: line 1: expected the header"), std::string::npos);

	std::filesystem::rename(dir.file("loops.csv"), dir.file("loops.csv.partial"));
	EXPECT_NE(message(dir.path()).find("the run was interrupted"), std::string::npos);
}

TEST(Evaluation, TheRecallBreakdownShowsWhereEachStreamLosesRevisits)
{
	const Evaluation e = evaluateHandMadeRun();
	ASSERT_EQ(e.revisit_directions.size(), 4u);
	for (const auto d : e.revisit_directions) EXPECT_EQ(d, RevisitDirection::Reverse) << "frames 6-9 drive back";
	ASSERT_EQ(e.breakdown.size(), 4u) << "two streams, two directions";
	const RecallBreakdown* video = nullptr;
	const RecallBreakdown* lidar = nullptr;
	for (const auto& b : e.breakdown)
	{
		if (b.direction == RevisitDirection::Same)
		{
			EXPECT_EQ(b.revisit_queries, 0u);
			EXPECT_EQ(b.best_candidate_true + b.top_k_true + b.tentative_true + b.accepted_true, 0u);
			continue;
		}
		(b.stream == "video" ? video : lidar) = &b;
	}
	ASSERT_TRUE(video && lidar);
	EXPECT_EQ(video->revisit_queries, 4u);
	EXPECT_EQ(video->best_candidate_true, 3u) << "6, 8 and 9; 7's best is 41 m away";
	EXPECT_EQ(video->top_k_true, 4u) << "7's second candidate is its place";
	EXPECT_EQ(video->tentative_true, 1u) << "6 (7's loop is false, 8 and 9 have none)";
	EXPECT_EQ(video->accepted_true, 1u);
	EXPECT_EQ(lidar->revisit_queries, 4u);
	EXPECT_EQ(lidar->best_candidate_true, 0u) << "no lidar candidates in this run";
	EXPECT_EQ(lidar->tentative_true, 3u) << "6, 8 and 9 (7's is below the threshold)";
	EXPECT_EQ(lidar->accepted_true, 2u) << "9's was rejected";
}
