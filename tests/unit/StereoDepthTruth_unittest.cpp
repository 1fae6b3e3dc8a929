/* Multi-sensor place recognition (placerec). */
// The stereo matcher's points against the simulator's exact geometry: each
// triangulated point's depth against the range a ray through its left pixel
// travels before it hits the world.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/features/SiftExtractor.h>
#include <placerec/features/StereoMatcher.h>
#include <placerec/sim/RayCaster.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/StereoRenderer.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

using namespace placerec;
using namespace placerec::sim;

namespace
{
struct DepthTally
{
	size_t points = 0, wrong = 0, near_wrong = 0, near = 0;
};

double share(size_t part, size_t whole) { return whole ? double(part) / double(whole) : 0.0; }

/** Stereo points along a route of `profile` `seed`, each checked against
 * the ray cast through its left pixel, one tally for each of `matchers`
 * (options that differ in stereo matching only: the frames are rendered
 * and their SIFT features extracted once, with the first). Wrong: the
 * triangulated depth is off the true one by more than three of its own
 * sigmas and a tenth of the depth (or the ray meets nothing within 500 m
 * and the point lies nearer than 100 m). Near: true depth under 20 m, where
 * verification draws its translation from. */
std::vector<DepthTally> tallyStereoDepths(
	Profile profile, uint64_t seed, int frames, const std::vector<SiftOptions>& matchers)
{
	const World w = generateWorld({profile, seed, 3000});
	const Route route(w, 10.0);
	StereoRenderer renderer(w, daylightAt(12), StereoRigOptions{});
	const RayCaster caster(w);
	const mrpt::img::TCamera K = renderer.intrinsics();
	const SiftExtractor sift(matchers.front());
	std::vector<DepthTally> tallies(matchers.size());
	for (int k = 0; k < frames; k++)
	{
		const mrpt::math::TPose3D vehicle = route.poseAt(10.0 + 17.0 * k);
		cv::Mat L, R;
		renderer.render(vehicle, uint64_t(k), L, R);
		StereoPair pair;
		cv::cvtColor(L, pair.left, cv::COLOR_BGR2GRAY);
		cv::cvtColor(R, pair.right, cv::COLOR_BGR2GRAY);
		pair.fx = K.fx();
		pair.fy = K.fy();
		pair.cx = K.cx();
		pair.cy = K.cy();
		pair.baseline_m = 0.24;
		pair.left_camera_pose_on_vehicle = renderer.leftCameraOnVehicle();
		const SiftFeatures left = sift.extract(pair.left), right = sift.extract(pair.right);
		const mrpt::poses::CPose3D camera =
			mrpt::poses::CPose3D(vehicle) + mrpt::poses::CPose3D(pair.left_camera_pose_on_vehicle);
		const Eigen::Matrix3d Rwc = camera.getRotationMatrix().asEigen();
		for (size_t v = 0; v < matchers.size(); v++)
		{
			const SiftOptions& o = matchers[v];
			DepthTally& t = tallies[v];
			for (const StereoPoint& p : matchStereo(pair, left, right, o))
			{
				const cv::Point2f px = left.keypoints[p.left_index].pt;
				// Pixel centres: OpenGL samples at +0.5 (SimCamera's pinhole test).
				const Eigen::Vector3d ray_camera((px.x - 0.5 - pair.cx) / pair.fx, (px.y - 0.5 - pair.cy) / pair.fy, 1.0);
				const Eigen::Vector3d dir = (Rwc * ray_camera).normalized();
				const double origin[3] = {camera.x(), camera.y(), camera.z()}, direction[3] = {dir.x(), dir.y(), dir.z()};
				const auto hit = caster.cast(origin, direction, 500.0);
				const double Z = p.point_camera.z();
				// Depth sigma from the disparity's: Z^2 / (fx b) sqrt(2) sigma_px.
				const double sigma = Z * Z / (pair.fx * pair.baseline_m) * std::sqrt(2.0) * o.keypoint_sigma_px;
				t.points++;
				bool wrong;
				double true_z = 1e9;
				if (hit)
				{
					true_z = hit->range_m / ray_camera.norm();
					wrong = std::abs(Z - true_z) > std::max(3 * sigma, 0.1 * true_z);
				}
				else
					wrong = Z < 100;
				t.wrong += wrong;
				if (true_z < 20)
				{
					t.near++;
					t.near_wrong += wrong;
				}
			}
		}
	}
	return tallies;
}
}  // namespace

// The default stereo matcher (mutual matches) against one-way matching, on
// eight frames of a rural and an urban route (seed 7, 17 s apart). Within 20
// m, where verification's translation comes from, one way put 14.4% (rural)
// and 19.9% (urban) of its points at wrong depths, mutual matching 5.5% and
// 16.1%: leaves, gravel and cloud edges that have a look-alike on the row.
// The rest of the wrong points are mostly far (the sky, the horizon), where
// their covariance says so. (Before the renderer kept the camera near the
// origin, the figures were 15.0 / 26.1% and 5.3 / 12.0%, on pairs rendered
// with a wrong baseline; see the next test.)
TEST(StereoDepthTruth, MutualMatchesPutNearPointsWhereTheWorldIs)
{
	for (const Profile profile : {Profile::Rural, Profile::Urban})
	{
		const SiftOptions mutual;
		SiftOptions one_way;
		one_way.stereo_mutual = false;
		ASSERT_TRUE(mutual.stereo_mutual) << "the default";
		const std::vector<DepthTally> tallies = tallyStereoDepths(profile, 7, 8, {mutual, one_way});
		const DepthTally &m = tallies[0], &o = tallies[1];
		for (const auto& [name, t] : {std::pair{"mutual", m}, std::pair{"one way", o}})
			std::printf("%s, %s: %zu stereo points, %.1f%% wrong; %zu under 20 m, %.1f%% wrong\n", profileName(profile),
						name, t.points, 100 * share(t.wrong, t.points), t.near, 100 * share(t.near_wrong, t.near));
		const bool rural = profile == Profile::Rural;
		EXPECT_LT(share(m.near_wrong, m.near), rural ? 0.07 : 0.18) << profileName(profile);
		EXPECT_LT(share(m.near_wrong, m.near), (rural ? 0.5 : 0.9) * share(o.near_wrong, o.near)) << profileName(profile);
		// Most of what mutual matching drops was wrong.
		EXPECT_GT(double(o.wrong) - double(m.wrong), 0.6 * (double(o.points) - double(m.points))) << profileName(profile);
		EXPECT_GT(m.near, rural ? 500u : 150u) << profileName(profile);
	}
}

// MRPT 2.5's shaders compute at mediump, 16-bit floats on Mesa: with the
// world drawn at its own coordinates, a camera 128 - 256 m from the origin
// moved in 0.125 m jumps, and the stereo pair 0.24 m apart was rendered one
// or two jumps apart (depths 0.93 or 1.86 times the truth, frame by frame).
// Every 2 cm step sideways and forward must change the image.
TEST(StereoDepthTruth, TheCameraMovesSmoothlyFarFromTheOrigin)
{
	const World w = generateWorld({Profile::Rural, 7, 3000});
	const Route route(w, 10.0);
	// The route's pose farthest from the origin.
	mrpt::math::TPose3D far;
	for (double t = 0; t < route.duration(); t += 5)
	{
		const auto p = route.poseAt(t);
		if (std::hypot(p.x, p.y) > std::hypot(far.x, far.y)) far = p;
	}
	ASSERT_GT(std::hypot(far.x, far.y), 256.0) << "a pose where a 16-bit float's step is 0.25 m";
	StereoRenderer renderer(w, daylightAt(12), StereoRigOptions{});
	const mrpt::poses::CPose3D camera =
		mrpt::poses::CPose3D(far) + mrpt::poses::CPose3D(renderer.leftCameraOnVehicle());
	for (const auto& axis : {mrpt::math::TPoint3D(1, 0, 0), mrpt::math::TPoint3D(0, 0, 1)})
	{
		cv::Mat previous;
		for (int k = 0; k <= 10; k++)
		{
			const double d = 0.02 * k;
			const mrpt::poses::CPose3D moved = camera + mrpt::poses::CPose3D(axis.x * d, 0, axis.z * d, 0, 0, 0);
			cv::Mat image;
			renderer.renderRadiance(moved.asTPose(), image);
			if (!previous.empty())
			{
				cv::Mat diff;
				cv::absdiff(image, previous, diff);
				EXPECT_GT(cv::mean(diff)[0], 0.5) << (axis.x ? "sideways " : "forward ") << d << " m";
			}
			previous = image;
		}
	}
}
