/* Multi-sensor place recognition (placerec). */
// The project's loop closer inside MRPT's own graph-SLAM engine:
// CGraphSlamEngine over a short simulated drive, nodes by MRPT's
// CFixedIntervalsNRD, optimisation by its CLevMarqGSO, loops by
// PlaceRecognitionERD.
#include <gtest/gtest.h>
#include <mrpt/graphslam/CGraphSlamEngine.h>
#include <mrpt/opengl/CDisk.h>
#include <mrpt/opengl/CSphere.h>
#include <mrpt/graphslam/GSO/CLevMarqGSO.h>
#include <mrpt/graphslam/NRD/CFixedIntervalsNRD.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/TumFile.h>
#include <placerec/slam/PlaceRecognitionERD.h>

#include "TestData.h"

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
	// The shipped engine configuration: a node about every frame, no window.
	const std::string engine_ini = std::string(PLACEREC_SOURCE_DIR) + "/config-ini/graphslam.ini";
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
	graph.loadFromTextFile(dir.file("engine.graph"));
	std::cout << "CGraphSlamEngine: " << graph.nodeCount() << " nodes, " << graph.edgeCount() << " edges, "
			  << erd->framesProcessed() << " frames, " << erd->loopsRegistered() << " loops\n";
	EXPECT_GE(erd->framesProcessed(), 59u) << "all but the first frame, which precedes the first odometry record";
	EXPECT_GE(erd->loopsRegistered(), 1u) << "the route drives a street again from frame 22";
	EXPECT_GT(graph.nodeCount(), 40u);
	EXPECT_EQ(graph.edgeCount(), graph.nodeCount() - 1 + erd->loopsRegistered());
	// Each loop edge agrees with the optimised nodes it joins, within 1 m.
	// On the per-seed street networks the engine's optimised graph leaves
	// 0.7 - 0.9 m between early loop edges and their nodes (seed 27: 0.82
	// and 0.78 m; the single-route simulator's drive stayed under 0.5 m):
	// not explained yet (the frames' odometry anchoring to nodes, or the
	// engine's optimisation, with loops of several passes).
	size_t loop_edges = 0;
	for (const auto& [ends, edge] : graph.edges)
	{
		if (ends.second == ends.first + 1) continue;
		loop_edges++;
		const mrpt::poses::CPose3D between = graph.nodes.at(ends.second) - graph.nodes.at(ends.first);
		EXPECT_LT((between - edge.mean).norm(), 1.0) << ends.first << " -> " << ends.second;
	}
	EXPECT_EQ(loop_edges, erd->loopsRegistered());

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
	EXPECT_NE(out.find("Edge count                         : " + std::to_string(graph.edgeCount())), std::string::npos)
		<< out;
	EXPECT_NE(runCommand(binPath("placerec-graphslam") + " --ini " + engine_ini + " --rawlog " +
							 dir.file("d/drive.rawlog") + " --edge-reg CLoopCloserERD",
						 out),
			  0);
	EXPECT_NE(out.find("no 3-D decider or optimizer named 'CLoopCloserERD'"), std::string::npos) << out;
}
