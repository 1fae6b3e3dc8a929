/* Multi-sensor place recognition (placerec). */
// The trajectory errors against ground truth: the relative pose error per
// 100 m on drives whose errors are known by construction.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/TrajectoryError.h>

#include <cmath>

using namespace placerec;
using mrpt::poses::CPose3D;

namespace
{
/** A drive of `steps` 2 m steps, turning `turn_deg` a step, as driven
 * (truth) and as estimated with each step `scale` times as long and
 * turning `drift_deg` more, the whole estimate then moved by `offset`. */
void drive(size_t steps, double turn_deg, double scale, double drift_deg, const CPose3D& offset, Trajectory& truth,
		   Trajectory& estimate)
{
	CPose3D t, e;
	for (size_t i = 0; i < steps; i++)
	{
		truth.append(double(i), t.asTPose());
		estimate.append(double(i), (offset + e).asTPose());
		t = t + CPose3D(2, 0, 0, turn_deg * M_PI / 180, 0, 0);
		e = e + CPose3D(2 * scale, 0, 0, (turn_deg + drift_deg) * M_PI / 180, 0, 0);
	}
}
}  // namespace

TEST(RelativePoseError, IsZeroForTheTruthWhereverTheEstimateStarts)
{
	Trajectory truth, estimate;
	drive(300, 1.5, 1.0, 0.0, CPose3D(40, -7, 1, 2.0, 0, 0), truth, estimate);
	const RelativePoseError r = relativePoseError(estimate, truth);
	EXPECT_EQ(r.segments, 250u) << "every pose with 100 m of path after it";
	EXPECT_NEAR(r.translation_percent, 0, 1e-9);
	EXPECT_NEAR(r.rotation_deg_per_100m, 0, 1e-9);
}

TEST(RelativePoseError, AScaleErrorIsItsPercentageAndAHeadingDriftItsDegrees)
{
	Trajectory truth, estimate;
	drive(200, 0.0, 1.01, 0.0, CPose3D(), truth, estimate);
	RelativePoseError r = relativePoseError(estimate, truth);
	EXPECT_NEAR(r.translation_percent, 1.0, 1e-6) << "1% too long on a straight road";
	EXPECT_NEAR(r.rotation_deg_per_100m, 0, 1e-9);

	Trajectory truth2, estimate2;
	drive(200, 0.0, 1.0, 0.2, CPose3D(), truth2, estimate2);  // 0.2 degrees every 2 m
	r = relativePoseError(estimate2, truth2);
	EXPECT_NEAR(r.rotation_deg_per_100m, 10.0, 1e-6);
	EXPECT_GT(r.translation_percent, 5.0) << "the heading error bends the segment away";
	EXPECT_EQ(relativePoseError(estimate2, truth2, 1000.0).segments, 0u) << "no segment that long";
}
