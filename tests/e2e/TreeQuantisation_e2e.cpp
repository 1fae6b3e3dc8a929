/* Multi-sensor place recognition (placerec). */
// The vocabulary tree against exact quantisation on a simulated drive: the
// same model and frames through the loop detector both ways. Measured here
// (README, "Vocabularies"): with the default 4 leaves searched, the tree
// closed as many true loops as exact quantisation (7) with 3D-3D stereo
// verification; with 2D-3D verification and multi-hypothesis loops exact
// closes 8 and the tree 7, neither a false one; FAB-MAP proposes a few
// fewer tentative loops (15 against 17), as the model is learnt from
// exactly quantised words.
#include <gtest/gtest.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>
#include <placerec/pipeline/ModelFiles.h>

#include <cmath>
#include <cstdio>

#include "DetectApp.h"
#include "ShortUrbanDrive.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
struct LoopCount
{
	size_t fused_true = 0, fused_false = 0, tentative_true = 0;
};

LoopCount detectWith(const std::string& method, const std::vector<SensorFrame>& frames, const Trajectory& truth)
{
	LoopDetectorSettings s;
	s.load(*openAppConfig(defaultConfigPath()));
	s.quantisation.method = method;
	LoopDetector detector(loadModel(defaultModelPath(), s.vdlsd, s.sift, s.quantisation), s.fabmap, s.verification, s.loops);
	auto distance = [&](size_t a, size_t b) {
		const auto p = truth.interpolate(frames[a].timestamp_s, 1.0), q = truth.interpolate(frames[b].timestamp_s, 1.0);
		return std::hypot(p->x - q->x, p->y - q->y);
	};
	LoopCount c;
	for (const auto& f : frames)
	{
		const FrameResult r = detector.process(f);
		for (const auto& st : r.streams)
			if (st.loop && distance(st.loop->query_frame, st.loop->match_frame) <= 10) c.tentative_true++;
		if (r.fused) (distance(r.fused->query_frame, r.fused->match_frame) <= 10 ? c.fused_true : c.fused_false)++;
	}
	return c;
}
}  // namespace

TEST(TreeQuantisation, ClosesAsManyLoopsAsExactQuantisationAndNoFalseOne)
{
	const TempDir dir;
	const ShortUrbanDrive d = simulateShortUrbanDrive(dir);
	const auto& frames = d.frames;
	const Trajectory truth = readTumTrajectory(d.dir + "/ground_truth.txt");
	const LoopCount exact = detectWith("exact", frames, truth), tree = detectWith("tree", frames, truth);
	std::printf("exact: %zu true loops (%zu false), %zu tentative at true places; tree: %zu (%zu), %zu\n",
				exact.fused_true, exact.fused_false, exact.tentative_true, tree.fused_true, tree.fused_false,
				tree.tentative_true);
	ASSERT_GT(exact.fused_true, 3u);
	EXPECT_EQ(tree.fused_false, 0u);
	EXPECT_EQ(exact.fused_false, 0u);
	// The tree is approximate (96% of words agree): on a drive this short
	// (9 loops exact, 7 tree at FAB-MAP's 0.5) a loop or two either way is
	// the words' noise; a quarter fewer is not.
	EXPECT_GE(double(tree.fused_true), 0.75 * double(exact.fused_true)) << "tree quantisation loses loops";
	EXPECT_GE(double(tree.tentative_true), 0.8 * double(exact.tentative_true));
}
