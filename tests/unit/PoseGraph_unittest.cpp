/* Multi-sensor place recognition (placerec). */
// The drive's pose graph: MRPT's 3-D graph, its text format and its
// optimiser, on a square loop whose odometry drifts.
#include <gtest/gtest.h>
#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/slam/PoseGraph.h>

#include "TestData.h"

using namespace placerec;
using mrpt::poses::CPose3D;

namespace
{
/** A 40 m square driven twice, one pose every 2 m: the truth. */
std::vector<CPose3D> squareDrive()
{
	std::vector<CPose3D> poses;
	CPose3D p;
	for (int lap = 0; lap < 2; lap++)
		for (int side = 0; side < 4; side++)
			for (int k = 0; k < 20; k++)
			{
				poses.push_back(p);
				p = p + CPose3D(2, 0, 0, k == 19 ? M_PI / 2 : 0, 0, 0);
			}
	return poses;
}

mrpt::math::CMatrixDouble66 loopInformation()
{
	mrpt::math::CMatrixDouble66 info;
	info.setIdentity();
	info *= 1e4;
	return info;
}

/** The drifting graph: each step's yaw off by 0.2 degrees, every pose of
 * the second lap tied to the first lap's by an exact loop edge. */
PoseGraph driftingSquare(const std::vector<CPose3D>& truth, bool with_loops, Trajectory& ground_truth)
{
	PoseGraph g;
	CPose3D estimate;
	for (size_t i = 0; i < truth.size(); i++)
	{
		if (i > 0)
		{
			const CPose3D step = (truth[i] - truth[i - 1]) + CPose3D(0, 0, 0, 0.2 * M_PI / 180, 0, 0);
			estimate = estimate + step;
		}
		g.addNode(i, double(i), estimate.asTPose());
		if (i > 0) g.addOdometryEdge(i - 1, i, (truth[i] - truth[i - 1]).asTPose());
		ground_truth.append(double(i), truth[i].asTPose());
	}
	if (with_loops)
		for (size_t i = 80; i < truth.size(); i += 5)
			g.addLoopEdge(i - 80, i, (truth[i] - truth[i - 80]).asTPose(), loopInformation());
	return g;
}
}  // namespace

TEST(PoseGraph, LoopEdgesCorrectTheDrift)
{
	const auto truth = squareDrive();
	Trajectory gt;
	PoseGraph g = driftingSquare(truth, true, gt);
	EXPECT_EQ(g.nodes(), truth.size());
	EXPECT_EQ(g.loopEdges(), 16u);
	EXPECT_EQ(g.edges(), truth.size() - 1 + 16);
	const TrajectoryError before = absoluteTrajectoryError(g.trajectory(), gt);
	const PoseGraphOptimisation o = g.optimise();
	const TrajectoryError after = absoluteTrajectoryError(g.trajectory(), gt);
	std::cout << "square drive: ATE " << before.rmse_m << " m before, " << after.rmse_m << " m after, "
			  << o.iterations << " iterations, squared error " << o.initial_squared_error << " -> "
			  << o.final_squared_error << "\n";
	EXPECT_GT(before.rmse_m, 1.0) << "the odometry has drifted";
	EXPECT_LT(after.rmse_m, 0.05) << "the loops pull it back";
	EXPECT_LT(o.final_squared_error, 1e-3 * o.initial_squared_error);
	EXPECT_GE(o.iterations, 1u);
}

TEST(PoseGraph, WithoutLoopsTheOptimiserKeepsTheOdometry)
{
	const auto truth = squareDrive();
	Trajectory gt;
	PoseGraph g = driftingSquare(truth, false, gt);
	const Trajectory before = g.trajectory();
	g.optimise();
	const TrajectoryError moved = absoluteTrajectoryError(g.trajectory(), before);
	EXPECT_LT(moved.rmse_m, 1e-3) << "a consistent chain has nothing to correct";
}

TEST(PoseGraph, TextFileIsMrptsGraphFormat)
{
	test::TempDir dir;
	const auto truth = squareDrive();
	Trajectory gt;
	PoseGraph g = driftingSquare(truth, true, gt);
	g.save(dir.file("g.graph"));
	// MRPT's own reader gets the same nodes and edges back.
	mrpt::graphs::CNetworkOfPoses3DInf loaded;
	loaded.loadFromTextFile(dir.file("g.graph"));
	EXPECT_EQ(loaded.nodes.size(), truth.size());
	EXPECT_EQ(loaded.edgeCount(), truth.size() - 1 + 16);
	const auto edge = loaded.edges.find({0, 80});
	ASSERT_NE(edge, loaded.edges.end());
	EXPECT_NEAR(edge->second.mean.norm(), 0, 1e-6) << "lap 2 starts where lap 1 did";
	EXPECT_NEAR(edge->second.cov_inv(0, 0), 1 / (0.05 * 0.05), 1e-3) << "1e4 capped at loop_min_sigma_m = 0.05";
	const std::string text = test::readFile(dir.file("g.graph"));
	EXPECT_EQ(text.rfind("VERTEX3 ", 0), 0u) << text.substr(0, 80);
	EXPECT_NE(text.find("\nEDGE3 "), std::string::npos);
}

TEST(PoseGraph, LoopInformationIsCappedAtTheFloors)
{
	test::TempDir dir;
	PoseGraphOptions o;
	o.loop_min_sigma_m = 0.1;
	o.loop_min_sigma_deg = 1.0;
	PoseGraph g(o);
	g.addNode(0, 0, {});
	g.addNode(1, 1, mrpt::math::TPose3D(1, 0, 0, 0, 0, 0));
	mrpt::math::CMatrixDouble66 huge;
	huge.setIdentity();
	huge *= 1e9;
	g.addLoopEdge(0, 1, mrpt::math::TPose3D(1, 0, 0, 0, 0, 0), huge);
	EXPECT_THROW(g.addLoopEdge(0, 7, {}, huge), std::invalid_argument) << "frame 7 has no node";
	g.save(dir.file("g.graph"));
	mrpt::graphs::CNetworkOfPoses3DInf loaded;
	loaded.loadFromTextFile(dir.file("g.graph"));
	const auto& info = loaded.edges.find({0, 1})->second.cov_inv;
	EXPECT_NEAR(info(0, 0), 1 / (0.1 * 0.1), 1e-6);
	const double sr = 1.0 * M_PI / 180;
	EXPECT_NEAR(info(3, 3), 1 / (sr * sr), 1e-5 / (sr * sr)) << "the text format keeps 6 digits";
}

namespace
{
/** Out 100 steps of 2 m and back, the odometry's yaw off by 0.05 degrees a
 * step; the way back's pose k (100 <= k < 200) sees the way out's 199 - k
 * (a loop edge, exact). */
struct OutAndBack
{
	std::vector<CPose3D> truth, odometry;
};
OutAndBack outAndBack()
{
	OutAndBack d;
	CPose3D p, estimate;
	for (int k = 0; k < 200; k++)
	{
		if (k > 0)
		{
			const CPose3D step(k == 100 ? 0 : 2, 0, 0, k == 100 ? M_PI : 0, 0, 0);
			p = p + step;
			estimate = estimate + step + CPose3D(0, 0, 0, 0.05 * M_PI / 180, 0, 0);
		}
		d.truth.push_back(p);
		d.odometry.push_back(estimate);
	}
	return d;
}
/** Adds the nodes [from, to) and their odometry edges, and the loops whose
 * query is among them. */
void addStretch(PoseGraph& g, const OutAndBack& d, size_t from, size_t to)
{
	for (size_t k = from; k < to; k++)
	{
		g.addNode(k, double(k), d.odometry[k].asTPose());
		if (k > 0) g.addOdometryEdge(k - 1, k, (d.odometry[k] - d.odometry[k - 1]).asTPose());
	}
	for (size_t k = std::max<size_t>(from, 100); k < to; k++)
		g.addLoopEdge(199 - k, k, (d.truth[k] - d.truth[199 - k]).asTPose(), loopInformation());
}
}  // namespace

// Online, an optimisation judges the new loops moving only the nodes they
// can pull on: the stretch since the last loop that closed and the
// neighbourhoods of their match frames. The rest of the graph stays
// exactly where it was, so the cost does not grow with the drive; solved
// whole at the end, the graph reaches what solving it at once gives.
TEST(PoseGraph, NewLoopsMoveOnlyTheNodesNearThem)
{
	const OutAndBack d = outAndBack();
	PoseGraphOptions o;
	o.robust_window_m = 10;
	PoseGraph online(o);
	addStretch(online, d, 0, 150);
	online.optimise(OptimisationScope::NewLoops);
	const Trajectory before = online.trajectory();
	addStretch(online, d, 150, 200);
	const PoseGraphOptimisation r = online.optimise(OptimisationScope::NewLoops);
	EXPECT_GE(r.rounds, 1u);
	// The new loops (queries 150 - 199) match frames 49 - 0, so frames up
	// to 54 (10 m past the last match) may move, and the stretch from 10 m
	// before frame 149 (the last loop that closed before them) on.
	size_t held = 0, moved = 0;
	for (size_t k = 0; k < 150; k++)
	{
		const auto now = online.pose(k);
		ASSERT_TRUE(now);
		const auto was = before.poses()[k].pose;
		const bool same = now->x == was.x && now->y == was.y && now->yaw == was.yaw;
		if (k > 55 && k < 144)
		{
			EXPECT_TRUE(same) << "frame " << k << " is far from the new loops";
			held += same;
		}
		else if (!same)
			moved++;
	}
	EXPECT_EQ(held, 88u);
	EXPECT_GT(moved, 40u) << "the new loops pull on their match frames' stretch";

	Trajectory truth;
	for (size_t k = 0; k < d.truth.size(); k++) truth.append(double(k), d.truth[k].asTPose());
	PoseGraph at_once(o);
	addStretch(at_once, d, 0, 200);
	const double odometry_m = absoluteTrajectoryError(at_once.trajectory(), truth).rmse_m;
	at_once.optimise();
	const double online_m = absoluteTrajectoryError(online.trajectory(), truth).rmse_m;
	online.optimise(OptimisationScope::WholeGraph);
	const double whole_m = absoluteTrajectoryError(online.trajectory(), truth).rmse_m;
	const double at_once_m = absoluteTrajectoryError(at_once.trajectory(), truth).rmse_m;
	std::cout << "out and back: odometry " << odometry_m << " m, online " << online_m << " m, solved whole "
			  << whole_m << " m, at once " << at_once_m << " m\n";
	EXPECT_GT(odometry_m, 1.0);
	EXPECT_LT(online_m, 0.2 * odometry_m);
	EXPECT_LT(whole_m, 0.01);
	EXPECT_NEAR(whole_m, at_once_m, 0.005);
	for (const auto& w : online.loopWeights()) EXPECT_FALSE(w.rejected) << w.match << " -> " << w.query;
}

TEST(TrajectoryError, RigidlyMovedCopyHasNoErrorAndAnOffsetShows)
{
	Trajectory gt, moved, bent;
	const CPose3D T(5, -3, 1, 0.7, 0.05, -0.02);
	for (int i = 0; i < 50; i++)
	{
		const CPose3D p(i * 1.0, std::sin(i * 0.2) * 4, 0, i * 0.05, 0, 0);
		gt.append(i, p.asTPose());
		moved.append(i, (T + p).asTPose());
		bent.append(i, (p + CPose3D(0, 0, i == 25 ? 2.0 : 0.0, 0, 0, 0)).asTPose());
	}
	const auto e = absoluteTrajectoryError(moved, gt);
	EXPECT_EQ(e.poses, 50u);
	EXPECT_NEAR(e.rmse_m, 0, 1e-9);
	const auto b = absoluteTrajectoryError(bent, gt);
	EXPECT_GT(b.max_m, 1.8);
	EXPECT_LT(b.max_m, 2.0);
	EXPECT_NEAR(b.rmse_m, std::sqrt((b.max_m * b.max_m + 49 * 0.04 * 0.04) / 50), 0.05);
}

TEST(TrajectoryError, LoopTruthMeasuresPlaceDistanceAndTransformError)
{
	Trajectory gt;
	gt.append(0, CPose3D(10, 0, 0, 0, 0, 0).asTPose());
	gt.append(100, CPose3D(12, 1, 0, M_PI, 0, 0).asTPose());
	// The query (t 100) in the match's (t 0) frame: 2 m ahead, 1 m left,
	// turned around.
	const mrpt::math::TPose3D exact(2, 1, 0, M_PI, 0, 0);
	const LoopTruth t = loopAgainstGroundTruth(gt, 100, 0, exact);
	ASSERT_TRUE(t.known);
	EXPECT_NEAR(t.distance_m, std::sqrt(5.0), 1e-9);
	EXPECT_NEAR(t.translation_error_m, 0, 1e-9);
	EXPECT_NEAR(t.rotation_error_deg, 0, 1e-6);
	EXPECT_TRUE(t.isTrue());
	const LoopTruth off = loopAgainstGroundTruth(gt, 100, 0, mrpt::math::TPose3D(2, 1, 0, M_PI - 0.1, 0, 0));
	EXPECT_NEAR(off.rotation_error_deg, 0.1 * 180 / M_PI, 1e-6);
	EXPECT_FALSE(off.isTrue()) << "5.7 degrees off";
	EXPECT_FALSE(loopAgainstGroundTruth(gt, 300, 0, exact).known);
}
