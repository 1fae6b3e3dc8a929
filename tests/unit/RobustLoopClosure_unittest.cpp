/* Multi-sensor place recognition (placerec). */
// Robust loop closure: on simulated drives (the simulator's routes with
// their exact poses, odometry that drifts, a loop at every revisit), false
// loops planted between far-apart frames, 10% and 20% as many as the true
// ones, must neither move the optimised trajectory by more than 10% of the
// clean graph's error nor keep their weight.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/World.h>
#include <placerec/slam/PoseGraph.h>

#include <cmath>
#include <iostream>
#include <random>

#include "CappedLoopInformation.h"

using namespace placerec;
using mrpt::poses::CPose3D;

namespace
{
/** A drive's poses, one a second, and its revisits: pairs (earlier, later)
 * of frames within 4 m of each other, 30 or more frames apart. */
struct SimulatedDrive
{
	std::vector<CPose3D> truth;
	std::vector<std::pair<size_t, size_t>> revisits;
};

SimulatedDrive simulatedDrive(sim::Profile profile, uint64_t seed)
{
	const sim::World world = sim::generateWorld({profile, seed, 3000});
	const sim::Route route(world, profile == sim::Profile::Urban ? 8.0 : 11.0);
	SimulatedDrive d;
	for (double t = 0; t < route.duration(); t += 1.0) d.truth.emplace_back(route.poseAt(t));
	for (size_t i = 30; i < d.truth.size(); i += 3)
	{
		size_t best = i;
		double nearest = 4.0;
		for (size_t j = 0; j + 30 <= i; j++)
			if (const double dist = d.truth[i].distanceTo(d.truth[j]); dist < nearest) nearest = dist, best = j;
		if (best != i) d.revisits.emplace_back(best, i);
	}
	return d;
}

/** The drive's graph: odometry with a yaw bias of 0.02 degrees a step and
 * 1% noise, the true loops (truth within 2 cm and 0.05 degrees), and
 * `planted` false loops between frames over 50 m apart, each a plausible
 * verifier's mistake (a few metres, the same or the opposite heading). */
struct PlantedLoop
{
	size_t match, query;
};
PoseGraph graphOf(
	const SimulatedDrive& d, double yaw_bias_deg, size_t planted, RobustLoops robust,
	std::vector<PlantedLoop>& planted_out, Trajectory& gt)
{
	std::mt19937 rng(17);
	std::normal_distribution<double> unit(0, 1);
	std::uniform_real_distribution<double> uniform(-1, 1);
	PoseGraphOptions options;
	options.robust_loops = robust;
	PoseGraph g(options);
	CPose3D estimate = d.truth[0];
	gt = Trajectory();
	for (size_t i = 0; i < d.truth.size(); i++)
	{
		CPose3D step;
		if (i > 0)
		{
			const CPose3D truth_step = d.truth[i] - d.truth[i - 1];
			const double len = truth_step.norm();
			step = truth_step + CPose3D(0.01 * len * unit(rng), 0.005 * len * unit(rng), 0, (yaw_bias_deg + 0.02 * unit(rng)) * M_PI / 180, 0, 0);
			estimate = estimate + step;
		}
		g.addNode(i, double(i), estimate.asTPose());
		if (i > 0) g.addOdometryEdge(i - 1, i, step.asTPose());
		gt.append(double(i), d.truth[i].asTPose());
	}
	for (const auto& [a, b] : d.revisits)
	{
		const CPose3D noise(0.02 * unit(rng), 0.02 * unit(rng), 0.01 * unit(rng), 0.05 * M_PI / 180 * unit(rng), 0, 0);
		g.addLoopEdge(a, b, ((d.truth[b] - d.truth[a]) + noise).asTPose(), test::cappedLoopInformation());
	}
	planted_out.clear();
	std::uniform_int_distribution<size_t> frame(0, d.truth.size() - 1);
	while (planted_out.size() < planted)
	{
		size_t a = frame(rng), b = frame(rng);
		if (a > b) std::swap(a, b);
		if (b - a < 30 || d.truth[a].distanceTo(d.truth[b]) < 50) continue;
		const double yaw = (uniform(rng) > 0 ? 0.0 : M_PI) + uniform(rng) * 5 * M_PI / 180;
		g.addLoopEdge(a, b, CPose3D(3 * uniform(rng), uniform(rng), 0, yaw, 0, 0).asTPose(), test::cappedLoopInformation());
		planted_out.push_back({a, b});
	}
	return g;
}

struct Outcome
{
	double ate_m = 0;
	size_t planted_kept = 0, true_rejected = 0;
};

Outcome optimised(const SimulatedDrive& d, double yaw_bias_deg, double fraction, RobustLoops robust)
{
	std::vector<PlantedLoop> planted;
	Trajectory gt;
	PoseGraph g =
		graphOf(d, yaw_bias_deg, size_t(std::lround(fraction * double(d.revisits.size()))), robust, planted, gt);
	const TrajectoryError odometry = absoluteTrajectoryError(g.trajectory(), gt);
	const PoseGraphOptimisation run = g.optimise();
	std::cout << "    odometry ATE " << odometry.rmse_m << " m, " << run.rounds << " rounds, " << run.iterations
			  << " iterations\n";
	Outcome out;
	out.ate_m = absoluteTrajectoryError(g.trajectory(), gt).rmse_m;
	const auto weights = g.loopWeights();
	for (size_t k = 0; k < weights.size(); k++)
	{
		const bool is_planted = k >= d.revisits.size();
		if (is_planted && !weights[k].rejected) out.planted_kept++;
		if (!is_planted && weights[k].rejected) out.true_rejected++;
	}
	return out;
}
}  // namespace

// The only loop between two stretches of a drive has no neighbour to
// corroborate it and starts metres from closing; it is kept when the
// odometry can absorb it within its noise.
TEST(RobustLoopClosure, KeepsALoneTrueLoop)
{
	SimulatedDrive d = simulatedDrive(sim::Profile::Urban, 61);
	ASSERT_GE(d.revisits.size(), 20u);
	d.revisits = {d.revisits[d.revisits.size() / 2]};
	std::vector<PlantedLoop> planted;
	Trajectory gt;
	PoseGraph g = graphOf(d, 0.02, 0, RobustLoops::DynamicCovarianceScaling, planted, gt);
	const double odometry_m = absoluteTrajectoryError(g.trajectory(), gt).rmse_m;
	g.optimise();
	ASSERT_EQ(g.loopWeights().size(), 1u);
	EXPECT_FALSE(g.loopWeights()[0].rejected);
	EXPECT_DOUBLE_EQ(g.loopWeights()[0].weight, 1.0);
	PoseGraph plain = graphOf(d, 0.02, 0, RobustLoops::None, planted, gt);
	plain.optimise();
	const double plain_m = absoluteTrajectoryError(plain.trajectory(), gt).rmse_m;
	std::cout << "one loop: odometry " << odometry_m << " m, least squares " << plain_m << " m\n";
	EXPECT_NEAR(absoluteTrajectoryError(g.trajectory(), gt).rmse_m, plain_m, 0.01);
}

/** A simulated route and its odometry's yaw bias a step (degrees). */
struct DriftingDrive
{
	sim::Profile profile;
	uint64_t seed;
	double yaw_bias_deg;
};

void PrintTo(const DriftingDrive& d, std::ostream* os)
{
	*os << (d.profile == sim::Profile::Urban ? "urban " : "rural ") << d.seed << ", yaw bias " << d.yaw_bias_deg
		<< " degrees a step";
}

class RobustLoopClosure : public ::testing::TestWithParam<DriftingDrive>
{
};

TEST_P(RobustLoopClosure, PlantedFalseLoopsAreRejectedAndLeaveTheTrajectoryAlone)
{
	const auto [profile, seed, yaw_bias_deg] = GetParam();
	const SimulatedDrive d = simulatedDrive(profile, seed);
	ASSERT_GE(d.revisits.size(), 20u) << "the route revisits its streets";
	const Outcome clean = optimised(d, yaw_bias_deg, 0.0, RobustLoops::DynamicCovarianceScaling);
	const Outcome plain = optimised(d, yaw_bias_deg, 0.0, RobustLoops::None);
	std::cout << d.truth.size() << " frames, " << d.revisits.size() << " true loops: ATE " << clean.ate_m
			  << " m (least squares " << plain.ate_m << " m)\n";
	EXPECT_EQ(clean.true_rejected, 0u) << "a consistent graph keeps every loop";
	EXPECT_LE(clean.ate_m, 1.1 * plain.ate_m + 0.01) << "robustness costs a clean graph nothing";
	for (const double fraction : {0.1, 0.2})
	{
		const Outcome robust = optimised(d, yaw_bias_deg, fraction, RobustLoops::DynamicCovarianceScaling);
		const Outcome fooled = optimised(d, yaw_bias_deg, fraction, RobustLoops::None);
		std::cout << "  " << fraction * 100 << "% planted: ATE " << robust.ate_m << " m, " << robust.planted_kept
				  << " planted kept, " << robust.true_rejected << " true rejected (least squares: " << fooled.ate_m
				  << " m)\n";
		EXPECT_LE(robust.ate_m, 1.1 * clean.ate_m) << fraction;
		EXPECT_EQ(robust.planted_kept, 0u) << "every planted loop is reported as rejected";
		EXPECT_GT(fooled.ate_m, 2 * clean.ate_m) << "the planted loops ruin a plain least-squares map";
	}
}

// Odometry 3 - 6 m off at the end (0.02 degrees of yaw bias a step), and
// tens of metres off (0.1 degrees a step, as the held-out rural 201 drive's
// odometry: 35 m), where loops late in the drive start far from closing.
INSTANTIATE_TEST_SUITE_P(
	SimulatedDrives, RobustLoopClosure,
	::testing::Values(
		DriftingDrive{sim::Profile::Urban, 61, 0.02}, DriftingDrive{sim::Profile::Urban, 62, 0.02},
		DriftingDrive{sim::Profile::Rural, 63, 0.02}, DriftingDrive{sim::Profile::Rural, 64, 0.02},
		DriftingDrive{sim::Profile::Urban, 61, 0.1}, DriftingDrive{sim::Profile::Rural, 64, 0.1}),
	[](const auto& info) {
		return std::string(info.param.profile == sim::Profile::Urban ? "urban" : "rural") +
			   std::to_string(info.param.seed) + (info.param.yaw_bias_deg > 0.05 ? "_drifting" : "");
	});
