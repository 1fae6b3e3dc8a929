/* Multi-sensor place recognition (placerec). */
// The video stream's neighbour hypotheses ([loop_detection]
// video_neighbour_hypotheses): a detector that verifies the places either
// side of FAB-MAP's best candidate when none of its hypotheses verifies,
// beside one that does not, frame by frame on the same drive.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/ModelFiles.h>

#include "ShortUrbanDrive.h"

using namespace placerec;
using namespace placerec::test;

TEST(NeighbourHypotheses, AreVerifiedOnlyWhenNoHypothesisIsAndAreTheBestCandidatesNeighbours)
{
	const TempDir dir;
	const ShortUrbanDrive d = simulateShortUrbanDrive(dir);
	const LoopDetectorSettings& s = d.settings;
	const Trajectory truth = readTumTrajectory(d.dir + "/ground_truth.txt");
	// The video stream alone: the lidar stream has no neighbour hypotheses
	// by default, and two detectors of both streams would double the cost.
	std::vector<StreamModel> models;
	for (auto& m : loadModel(defaultModelPath(), s.vdlsd, s.sift, s.quantisation))
		if (m.stream() == "video") models.push_back(std::move(m));
	ASSERT_EQ(models.size(), 1u);
	LoopDetectionOptions with = s.loops, without = s.loops;
	with.video_neighbour_hypotheses = 1;
	without.video_neighbour_hypotheses = 0;
	with.parallel_streams = without.parallel_streams = false;
	LoopDetector a(models, s.fabmap, s.verification, with), b(models, s.fabmap, s.verification, without);
	std::vector<double> frame_time;
	size_t neighbours_verified = 0, accepted_by_a_neighbour = 0;
	for (const auto& f : d.frames)
	{
		frame_time.push_back(f.timestamp_s);
		const FrameResult x = a.process(f), y = b.process(f);
		ASSERT_EQ(x.streams.size(), y.streams.size());
		for (size_t k = 0; k < x.streams.size(); k++)
		{
			const auto& lx = x.streams[k].loop;
			const auto& ly = y.streams[k].loop;
			ASSERT_EQ(lx.has_value(), ly.has_value()) << "frame " << f.index;
			if (!lx) continue;
			// FAB-MAP's hypotheses are the same, verified the same.
			const size_t fabmap_hypotheses = ly->hypotheses.size();
			ASSERT_GE(lx->hypotheses.size(), fabmap_hypotheses) << "frame " << f.index;
			EXPECT_EQ(lx->fabmap_hypotheses, fabmap_hypotheses) << "frame " << f.index;
			EXPECT_EQ(ly->fabmap_hypotheses, fabmap_hypotheses) << "frame " << f.index;
			bool any = false;
			for (size_t h = 0; h < fabmap_hypotheses; h++)
			{
				EXPECT_EQ(lx->hypotheses[h].match_frame, ly->hypotheses[h].match_frame) << "frame " << f.index;
				EXPECT_EQ(lx->hypotheses[h].verification.accepted, ly->hypotheses[h].verification.accepted);
				any = any || ly->hypotheses[h].verification.accepted;
			}
			const size_t extra = lx->hypotheses.size() - fabmap_hypotheses;
			if (any)
			{
				// A verified hypothesis needs no neighbours.
				EXPECT_EQ(extra, 0u) << x.streams[k].stream << " frame " << f.index;
				EXPECT_EQ(lx->match_frame, ly->match_frame) << "frame " << f.index;
				continue;
			}
			// At most one place each side of the best candidate (every frame
			// of this drive is a place), none of them a hypothesis already,
			// none among the most recent frames.
			EXPECT_LE(extra, 2u) << "frame " << f.index;
			const size_t best = lx->hypotheses.front().match_frame;
			for (size_t h = fabmap_hypotheses; h < lx->hypotheses.size(); h++)
			{
				const size_t m = lx->hypotheses[h].match_frame;
				EXPECT_TRUE(m + 1 == best || m == best + 1) << "frame " << f.index << ": " << m << " beside " << best;
				EXPECT_LT(m + size_t(s.fabmap.exclude_recent_places), f.index) << "frame " << f.index;
				for (size_t g = 0; g < fabmap_hypotheses; g++) EXPECT_NE(m, lx->hypotheses[g].match_frame);
				neighbours_verified++;
			}
			// The other detector verified nothing here: a loop is a neighbour's.
			EXPECT_FALSE(ly->verification.accepted) << "frame " << f.index;
			if (!lx->verification.accepted) continue;
			accepted_by_a_neighbour++;
			// A loop a neighbour gave is a true one: within 8 m in the truth.
			const auto pq = truth.interpolate(f.timestamp_s), pm = truth.interpolate(frame_time.at(lx->match_frame));
			ASSERT_TRUE(pq && pm);
			EXPECT_LT(mrpt::poses::CPose3D(*pq).distanceTo(mrpt::poses::CPose3D(*pm)), 8.0) << "frame " << f.index;
		}
	}
	std::printf("%zu neighbour hypotheses verified, %zu video loops accepted through one\n", neighbours_verified,
				accepted_by_a_neighbour);
	EXPECT_GT(neighbours_verified, 0u);
}
