/* Multi-sensor place recognition (placerec). */
// How the pose graph's cost grows with the drive: a long simulated route
// (the soak's world, urban seed 61), a frame every `spacing` metres, odometry
// that drifts (1% noise, a yaw bias a step), and a verified loop at every
// frame that has an earlier frame within 4 m driven 60 m or more before (a
// loop closer at its best). The frames go through DrivePoseGraphBuilder as
// DriveLoopCloser feeds it (a node a frame, the loops as found, the graph so
// far optimised every optimise_every_loops new loop edges), then the drive's
// graph is optimised at the end as placerec-detect does. A Markdown row per
// drive length: the online optimisations' total and last times, the
// milliseconds a frame over the first and the last 1,000 frames, the end's
// optimisation, and the trajectory error online and at the end.
//
//   build/bin/placerec_bench_loop_closer_scale [--ini FILE] [--spacing M] FRAMES [FRAMES...]
#include <mrpt/config/CConfigFile.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/pipeline/TrajectoryError.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/World.h>
#include <placerec/slam/DrivePoseGraph.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "CappedLoopInformation.h"

using namespace placerec;
using mrpt::poses::CPose3D;

namespace
{
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0)
{
	return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Drive
{
	std::vector<CPose3D> truth, odometry;
	std::vector<FusedLoop> loops;  ///< in the order found (by query frame)
};

Drive simulatedDrive(size_t frames, double spacing_m)
{
	const sim::World world = sim::generateWorld({sim::Profile::Urban, 61, double(frames) * spacing_m * 1.2});
	const sim::Route route(world, 8.0);
	Drive d;
	std::mt19937 rng(17);
	std::normal_distribution<double> unit(0, 1);
	const double dt = spacing_m / 8.0;
	for (double t = 0; t < route.duration() && d.truth.size() < frames; t += dt)
		d.truth.emplace_back(route.poseAt(t));
	// Revisits by a grid of 4 m cells (the nearest earlier frame 60 m or
	// more back along the route).
	std::map<std::pair<long, long>, std::vector<size_t>> cells;
	const auto cellOf = [](const CPose3D& p) {
		return std::pair{long(std::floor(p.x() / 4)), long(std::floor(p.y() / 4))};
	};
	const size_t back = size_t(std::ceil(60 / spacing_m));
	CPose3D estimate = d.truth[0];
	for (size_t i = 0; i < d.truth.size(); i++)
	{
		if (i > 0)
		{
			const CPose3D truth_step = d.truth[i] - d.truth[i - 1];
			const double len = truth_step.norm();
			estimate = estimate + (truth_step + CPose3D(0.01 * len * unit(rng), 0.005 * len * unit(rng), 0,
			                                            (0.02 + 0.02 * unit(rng)) * M_PI / 180, 0, 0));
		}
		d.odometry.push_back(estimate);
		if (i >= back) cells[cellOf(d.truth[i - back])].push_back(i - back);
		const auto [cx, cy] = cellOf(d.truth[i]);
		size_t best = i;
		double nearest = 4.0;
		for (long x = cx - 1; x <= cx + 1; x++)
			for (long y = cy - 1; y <= cy + 1; y++)
				if (const auto it = cells.find({x, y}); it != cells.end())
					for (size_t j : it->second)
						if (const double dist = d.truth[i].distanceTo(d.truth[j]); dist < nearest)
							nearest = dist, best = j;
		if (best == i) continue;
		FusedLoop l;
		l.match_frame = best;
		l.query_frame = i;
		const CPose3D noise(0.02 * unit(rng), 0.02 * unit(rng), 0.01 * unit(rng),
		                    0.05 * M_PI / 180 * unit(rng), 0, 0);
		l.T_match_query = ((d.truth[i] - d.truth[best]) + noise).asTPose();
		l.information = test::cappedLoopInformation();
		l.streams = "lidar";
		d.loops.push_back(l);
	}
	return d;
}

Trajectory trajectoryOf(const std::vector<CPose3D>& poses, double dt)
{
	Trajectory t;
	for (size_t i = 0; i < poses.size(); i++) t.append(double(i) * dt, poses[i].asTPose());
	return t;
}
}  // namespace

int main(int argc, char** argv)
{
	std::vector<std::string> args(argv + 1, argv + argc);
	PoseGraphOptions options;
	double spacing_m = 2.0;
	while (args.size() >= 2 && (args[0] == "--ini" || args[0] == "--spacing"))
	{
		if (args[0] == "--ini")
		{
			mrpt::config::CConfigFile ini(args[1]);
			options.load(ini);
		}
		else
			spacing_m = std::stod(args[1]);
		args.erase(args.begin(), args.begin() + 2);
	}
	if (args.empty())
	{
		std::fprintf(stderr, "usage: %s [--ini FILE] [--spacing M] FRAMES [FRAMES...]\n", argv[0]);
		return 2;
	}
	std::printf(
	    "| frames | loops | online optimisations | online ms (total, last) | ms a frame (first, last 1,000) "
	    "| end ms | "
	    "end rounds | rejected | ATE odometry / online / end |\n|---|---|---|---|---|---|---|---|---|\n");
	for (const std::string& a : args)
	{
		const size_t frames = std::stoul(a);
		const Drive d = simulatedDrive(frames, spacing_m);
		const double dt = 1.0;  // a frame a second: nodes settle a second later
		const Trajectory truth = trajectoryOf(d.truth, dt);
		const Trajectory full_odometry = trajectoryOf(d.odometry, dt);

		DrivePoseGraphBuilder online(options);
		Trajectory odometry_so_far;
		size_t next_loop = 0, since = 0, optimisations = 0;
		double online_ms = 0, last_ms = 0;
		std::vector<double> frame_ms;
		for (size_t i = 0; i < d.truth.size(); i++)
		{
			const auto t0 = Clock::now();
			online.addFrame(double(i) * dt);
			odometry_so_far.append(double(i) * dt, d.odometry[i].asTPose());
			for (; next_loop < d.loops.size() && d.loops[next_loop].query_frame == i; next_loop++)
				online.addLoop(d.loops[next_loop]);
			since += online.update(odometry_so_far, false);
			if (options.optimise_every_loops > 0 && since >= size_t(options.optimise_every_loops))
			{
				const auto t1 = Clock::now();
				online.optimise();
				last_ms = msSince(t1);
				online_ms += last_ms;
				optimisations++;
				since = 0;
			}
			frame_ms.push_back(msSince(t0));
		}
		online.update(full_odometry, true);
		const double online_ate = absoluteTrajectoryError(online.graph().graph.trajectory(), truth).rmse_m;
		const auto meanOf = [&](size_t from, size_t to)
		{
			double s = 0;
			for (size_t k = from; k < to; k++) s += frame_ms[k];
			return to > from ? s / double(to - from) : 0.0;
		};
		const size_t n = frame_ms.size(), window = std::min<size_t>(1000, n);

		DrivePoseGraph end = buildDrivePoseGraph(
		    [&]
		    {
			    std::vector<double> times;
			    for (size_t i = 0; i < n; i++) times.push_back(double(i) * dt);
			    return times;
		    }(),
		    full_odometry, {}, d.loops, options);
		const double odometry_ate = absoluteTrajectoryError(end.graph.trajectory(), truth).rmse_m;
		const PoseGraphOptimisation r = end.graph.optimise();
		const double end_ate = absoluteTrajectoryError(end.graph.trajectory(), truth).rmse_m;
		std::printf(
		    "| %zu | %zu | %zu | %.0f, %.0f | %.2f, %.2f | %.0f | %zu | %zu | %.3f / %.3f / %.3f m |\n", n,
		    d.loops.size(), optimisations, online_ms, last_ms, meanOf(0, window), meanOf(n - window, n),
		    r.milliseconds, r.rounds, r.loops_rejected, odometry_ate, online_ate, end_ate);
		std::fflush(stdout);
	}
	return 0;
}
