/* Multi-sensor place recognition (placerec). */
// The project's loop closer inside MRPT's own graph-SLAM engine:
// CGraphSlamEngine over a short simulated drive, nodes by MRPT's
// CFixedIntervalsNRD, optimisation by its CLevMarqGSO, loops by
// PlaceRecognitionERD.
#include <gtest/gtest.h>

#include <set>
#include <mrpt/graphslam/CGraphSlamEngine.h>
#include <mrpt/opengl/CDisk.h>
#include <mrpt/opengl/CSphere.h>
#include <mrpt/graphslam/GSO/CLevMarqGSO.h>
#include <mrpt/graphslam/NRD/CFixedIntervalsNRD.h>
#include <mrpt/core/format.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/io/TumFile.h>
#include <placerec/slam/DriveLoopCloser.h>
#include <placerec/slam/PlaceRecognitionERD.h>

#include "TestData.h"

#include <algorithm>
#include <set>

using namespace placerec;
using namespace placerec::test;
using Graph = mrpt::graphs::CNetworkOfPoses3DInf;

TEST(GraphSlamDecider, MrptsEngineClosesLoopsWithThePlaceRecogniser)
{
	TempDir dir;
	std::string out;
	// 60 frames: seed 27's route drives a street of its first loop again,
	// the same way, from about 150 m (frame 22) on (world.json's revisits).
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") +
							 " simulate --profile urban --seed 27 --length 1360 --rate 0.9 --speed 10"
							 " --azimuth-resolution 0.5 --image-format jpg --max-frames 60 --out " +
							 dir.file("d"),
						 out),
			  0)
		<< out;
	// The shipped engine configuration (a node about every frame, no
	// window) and placerec configuration, but for the loop closer
	// optimising every 5 loop edges instead of 10: the drive's first
	// revisit gives it 9 - 11 loops, and it is to be seen optimising online.
	const std::string source = std::string(PLACEREC_SOURCE_DIR) + "/config-ini/";
	std::string placerec_ini = readFile(source + "placerec.ini");
	const std::string every = "\noptimise_every_loops = 10\n";
	ASSERT_NE(placerec_ini.find(every), std::string::npos);
	placerec_ini.replace(placerec_ini.find(every), every.size(), "\noptimise_every_loops = 5\n");
	writeFile(dir.file("placerec.ini"), placerec_ini);
	std::string graphslam_ini = readFile(source + "graphslam.ini");
	const std::string config_line = "\nplacerec_config =\n";
	ASSERT_NE(graphslam_ini.find(config_line), std::string::npos);
	graphslam_ini.replace(graphslam_ini.find(config_line), config_line.size(),
						  "\nplacerec_config = " + dir.file("placerec.ini") + "\n");
	writeFile(dir.file("graphslam.ini"), graphslam_ini);
	const std::string engine_ini = dir.file("graphslam.ini");
	auto* nrd = new mrpt::graphslam::deciders::CFixedIntervalsNRD<Graph>();
	auto* erd = new PlaceRecognitionERD();
	auto* gso = new mrpt::graphslam::optimizers::CLevMarqGSO<Graph>();
	mrpt::graphslam::CGraphSlamEngine<Graph> engine(engine_ini, dir.file("d/drive.rawlog"), "", nullptr,
													nrd, erd, gso);
	RawlogReader reader(dir.file("d/drive.rawlog"));
	RawlogItem item;
	size_t entry = 0;
	while (reader.next(item))
	{
		if (!item.observation) continue;
		auto obs = item.observation;
		ASSERT_TRUE(engine.execGraphSlamStep(obs, entry)) << "entry " << entry;
		entry++;
	}
	Graph graph;
	engine.getGraph().saveToTextFile(dir.file("engine.graph"));
	// Every edge as the engine holds it: two loops can join the same pair
	// of nodes (frames anchored on the same nodes), and MRPT's loader
	// collapses duplicated edges by default.
	graph.loadFromTextFile(dir.file("engine.graph"), false);
	std::cout << "CGraphSlamEngine: " << graph.nodeCount() << " nodes, " << graph.edgeCount() << " edges, "
			  << erd->framesProcessed() << " frames, " << erd->loopsRegistered() << " loops\n";
	// Frames are grouped by the reader's rule and handed on once the log
	// has moved past them: every frame but the first (before the first
	// odometry record) and the last (nothing in the log follows it, and the
	// engine tells a decider of no end).
	EXPECT_EQ(erd->framesProcessed(), 58u);
	EXPECT_GE(erd->loopsRegistered(), 1u) << "the route drives a street again from frame 22";
	EXPECT_GT(graph.nodeCount(), 40u);
	EXPECT_EQ(graph.edgeCount(), graph.nodeCount() - 1 + erd->loopsRegistered());
	// Each loop edge is the true motion between the nodes it joins, and
	// agrees with the optimised nodes. The loops themselves are within 5 mm
	// of the truth (placerec-detect on this drive); an edge adds the
	// odometry from each frame to its node (up to a frame interval, 11 m,
	// its drift in the edge's information), and the truth is interpolated
	// between frames 1.1 s apart at the nodes' times: measured 0.05 - 0.56
	// m from the truth, and 0.00 - 0.27 m from the engine's optimised nodes.
	const Trajectory truth = readTumTrajectory(dir.file("d/ground_truth.txt"));
	size_t loop_edges = 0;
	std::set<std::pair<mrpt::graphs::TNodeID, mrpt::graphs::TNodeID>> odometry_edges;
	for (const auto& [ends, edge] : graph.edges)
	{
		// The first edge between consecutive nodes is the odometry's.
		if (ends.second == ends.first + 1 && odometry_edges.insert(ends).second) continue;
		loop_edges++;
		const auto t1 = erd->nodeTime(ends.first), t2 = erd->nodeTime(ends.second);
		ASSERT_TRUE(t1 && t2) << ends.first << " -> " << ends.second;
		const auto g1 = truth.interpolate(*t1, 1.2), g2 = truth.interpolate(*t2, 1.2);
		ASSERT_TRUE(g1 && g2) << ends.first << " -> " << ends.second;
		const mrpt::poses::CPose3D true_between = mrpt::poses::CPose3D(*g2) - mrpt::poses::CPose3D(*g1);
		EXPECT_LT((true_between - edge.mean).norm(), 1.0) << ends.first << " -> " << ends.second;
		const mrpt::poses::CPose3D between = graph.nodes.at(ends.second) - graph.nodes.at(ends.first);
		EXPECT_LT((between - edge.mean).norm(), 1.5) << ends.first << " -> " << ends.second;
		std::cout << mrpt::format("loop edge %u -> %u: %.3f m from the truth, %.3f m from the optimised nodes\n",
								  unsigned(ends.first), unsigned(ends.second), (true_between - edge.mean).norm(),
								  (between - edge.mean).norm());
	}
	EXPECT_EQ(loop_edges, erd->loopsRegistered());
	// The engine's optimised poses against the truth, beside the odometry
	// at the same times (the nodes' poses before any loop).
	DriveReader drive(dir.file("d/drive.rawlog"), DriveReaderOptions{});
	drive.read([](SensorFrame&) {});
	Trajectory optimised, odometry;
	for (const auto& [id, pose] : graph.nodes)
		if (const auto t = erd->nodeTime(id); t && drive.odometry().poseNear(*t, 1.0))
		{
			optimised.append(*t, pose.asTPose());
			odometry.append(*t, *drive.odometry().poseNear(*t, 1.0));
		}
	const TrajectoryError e_optimised = absoluteTrajectoryError(optimised, truth, 1.2);
	const TrajectoryError e_odometry = absoluteTrajectoryError(odometry, truth, 1.2);
	std::cout << mrpt::format("engine's optimised nodes %.3f m from the truth (RMS, %zu nodes), odometry %.3f m\n",
							  e_optimised.rmse_m, e_optimised.poses, e_odometry.rmse_m);
	EXPECT_GT(e_optimised.poses, 40u);
	EXPECT_LT(e_optimised.rmse_m, e_odometry.rmse_m);
	// The frames went through the loop closer placerec-detect runs: its
	// loops are the edges', and its own graph of the frames, optimised as
	// the loops came, is corrected against the odometry at the same
	// frames, and solved whole at the end at least as much (the loops
	// reach only the drive's second half: measured 0.821 m online, after
	// one optimisation at the fifth loop edge, and 0.625 m whole
	// against the odometry's 1.215 m).
	const DriveLoopCloser* closer = erd->loopCloser();
	ASSERT_NE(closer, nullptr);
	EXPECT_EQ(closer->loops().size(), erd->loopsRegistered() + erd->loopsOnOneNode());
	EXPECT_GE(closer->onlineOptimisations(), 1u);
	const auto odometryAt = [&](const Trajectory& at) {
		Trajectory o;
		for (const auto& p : at.poses())
			if (const auto q = drive.odometry().poseNear(p.timestamp_s, 1.0)) o.append(p.timestamp_s, *q);
		return o;
	};
	const Trajectory online = closer->trajectory();
	const double online_m = absoluteTrajectoryError(online, truth, 1.2).rmse_m;
	const double online_odometry_m = absoluteTrajectoryError(odometryAt(online), truth, 1.2).rmse_m;
	DrivePoseGraph end = closer->finish(drive.odometry());
	end.graph.optimise();
	const double end_m = absoluteTrajectoryError(end.graph.trajectory(), truth, 1.2).rmse_m;
	std::cout << mrpt::format("loop closer: %zu loops, %zu online optimisations; its frames %.3f m from the truth "
							  "(odometry %.3f m), solved whole %.3f m\n",
							  closer->loops().size(), closer->onlineOptimisations(), online_m, online_odometry_m,
							  end_m);
	EXPECT_LT(online_m, 0.75 * online_odometry_m);
	EXPECT_LT(end_m, online_m + 0.01);

	// The same through the project's app, which registers the decider by
	// name; MRPT's graph-slam reads what it writes.
	ASSERT_EQ(runCommand(binPath("placerec-graphslam") + " --list", out), 0) << out;
	EXPECT_NE(out.find("edge registration deciders (3-D): CEmptyERD PlaceRecognitionERD\n"), std::string::npos) << out;
	EXPECT_NE(out.find("CFixedIntervalsNRD"), std::string::npos) << out;
	ASSERT_EQ(runCommand(binPath("placerec-graphslam") + " --quiet --ini " + engine_ini + " --rawlog " +
							 dir.file("d/drive.rawlog") + " --out " + dir.file("app.graph"),
						 out),
			  0)
		<< out;
	EXPECT_NE(out.find(std::to_string(erd->loopsRegistered()) + " loops closed by PlaceRecognitionERD"),
			  std::string::npos)
		<< out;
	ASSERT_EQ(runCommand("graph-slam --3d --info -i " + dir.file("app.graph"), out), 0) << out;
	// graph-slam loads a graph with its duplicated edges collapsed.
	std::set<std::pair<mrpt::graphs::TNodeID, mrpt::graphs::TNodeID>> joined;
	for (const auto& [ends, edge] : graph.edges)
		joined.insert({std::min(ends.first, ends.second), std::max(ends.first, ends.second)});
	EXPECT_NE(out.find("Edge count                         : " + std::to_string(joined.size())), std::string::npos)
		<< out;
	EXPECT_NE(runCommand(binPath("placerec-graphslam") + " --ini " + engine_ini + " --rawlog " +
							 dir.file("d/drive.rawlog") + " --edge-reg CLoopCloserERD",
						 out),
			  0);
	EXPECT_NE(out.find("no 3-D decider or optimizer named 'CLoopCloserERD'"), std::string::npos) << out;
}
