/* Multi-sensor place recognition (placerec). */
// The loop detector's two streams on two threads (each through to its
// chosen hypothesis, the scans' registration alongside) against the same
// detector one stream after the other: every frame's loops, choices and
// transforms the same.
#include <gtest/gtest.h>
#include <placerec/pipeline/ModelFiles.h>

#include "ShortUrbanDrive.h"

using namespace placerec;
using namespace placerec::test;

TEST(ParallelStreams, GiveEveryFrameTheLoopsOfOneStreamAfterTheOther)
{
	const TempDir dir;
	const ShortUrbanDrive d = simulateShortUrbanDrive(dir);
	const LoopDetectorSettings& s = d.settings;
	const auto models = loadModel(defaultModelPath(), s.vdlsd, s.sift, s.quantisation);
	LoopDetectionOptions parallel = s.loops, serial = s.loops;
	parallel.parallel_streams = true;
	serial.parallel_streams = false;
	LoopDetector both(models, s.fabmap, s.verification, parallel), each(models, s.fabmap, s.verification, serial);
	size_t accepted = 0, refined = 0;
	for (const auto& f : d.frames)
	{
		const FrameResult a = both.process(f), b = each.process(f);
		ASSERT_EQ(a.streams.size(), b.streams.size());
		for (size_t k = 0; k < a.streams.size(); k++)
		{
			const auto& x = a.streams[k].loop;
			const auto& y = b.streams[k].loop;
			ASSERT_EQ(x.has_value(), y.has_value()) << "frame " << f.index;
			if (!x) continue;
			EXPECT_EQ(x->match_frame, y->match_frame) << "frame " << f.index;
			EXPECT_EQ(x->rank, y->rank) << "frame " << f.index;
			EXPECT_EQ(x->scan, y->scan) << "frame " << f.index;
			EXPECT_EQ(x->verification.accepted, y->verification.accepted) << "frame " << f.index;
			EXPECT_EQ(x->verification.reason, y->verification.reason) << "frame " << f.index;
			EXPECT_EQ(x->verification.T_match_query, y->verification.T_match_query) << "frame " << f.index;
			accepted += x->verification.accepted ? 1 : 0;
			refined += x->scanRefined() ? 1 : 0;
		}
		ASSERT_EQ(a.fused.has_value(), b.fused.has_value()) << "frame " << f.index;
	}
	std::printf("%zu accepted stream loops (%zu scan-refined), the same both ways\n", accepted, refined);
	EXPECT_GT(accepted, 3u);
	EXPECT_GT(refined, 0u);
}
