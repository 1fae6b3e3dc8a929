/* Multi-sensor place recognition (placerec). */
#include "TranslationProfile.h"

#include <placerec/core/PoseInformation.h>

#include "PinholeProjection.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace placerec
{
namespace
{
/** The query camera (rotation from the match vehicle frame, centre in it)
 * and each inlier's depth along its ray. */
struct RayFit
{
	Eigen::Matrix3d R;
	Eigen::Vector3d centre;
	std::vector<double> depths;
	double cost = 0;
};

/** Depths are kept in front of the match camera: a depth prior alone
 * would let a point pass behind it. */
constexpr double kMinDepth = 0.5;

/** Reprojection errors (inverse pixel variance `w`) plus the depth priors;
 * infinite when a point falls behind the query camera. */
double costOf(const PinholeCamera& cam, const RayFit& f, const std::vector<RayObservation>& obs, double w)
{
	double cost = 0;
	for (size_t k = 0; k < obs.size(); k++)
	{
		const Eigen::Vector3d c = f.R * (obs[k].origin + f.depths[k] * obs[k].ray - f.centre);
		if (c.z() < 0.1) return std::numeric_limits<double>::infinity();
		const Eigen::Vector2d e = pixelOf(cam, c) - obs[k].pixel;
		const double d = (f.depths[k] - obs[k].depth) / obs[k].depth_sigma;
		cost += w * e.squaredNorm() + d * d;
	}
	return cost;
}

/** Levenberg-Marquardt over the rotation, the centre within span(P) and
 * the depths; the depths are eliminated by their Schur complement (each
 * couples to the pose only). */
template <int M>
RayFit minimise(const PinholeCamera& cam, RayFit f, const std::vector<RayObservation>& obs,
				const Eigen::Matrix<double, 3, M>& P, double w)
{
	using Vec = Eigen::Matrix<double, 3 + M, 1>;
	using Mat = Eigen::Matrix<double, 3 + M, 3 + M>;
	f.cost = costOf(cam, f, obs, w);
	double mu = 1e-3;
	std::vector<Vec> H_pl(obs.size());
	std::vector<double> H_ll(obs.size()), g_l(obs.size());
	for (int iteration = 0; iteration < 100 && std::isfinite(f.cost); iteration++)
	{
		Mat H = Mat::Zero();
		Vec g = Vec::Zero();
		for (size_t k = 0; k < obs.size(); k++)
		{
			const Eigen::Vector3d c = f.R * (obs[k].origin + f.depths[k] * obs[k].ray - f.centre);
			const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, c);
			const Eigen::Vector2d e = pixelOf(cam, c) - obs[k].pixel;
			Eigen::Matrix<double, 2, 3 + M> A;
			A.template leftCols<3>() = -Jp * skew(c);	// rotation: c' = exp(dw) c
			A.template rightCols<M>() = -Jp * f.R * P;	// centre: C' = C + P ds
			const Eigen::Vector2d b = Jp * f.R * obs[k].ray;
			const double inv_prior = 1 / (obs[k].depth_sigma * obs[k].depth_sigma);
			H += w * A.transpose() * A;
			g += w * A.transpose() * e;
			H_pl[k] = w * A.transpose() * b;
			H_ll[k] = w * b.squaredNorm() + inv_prior;
			g_l[k] = w * b.dot(e) + (f.depths[k] - obs[k].depth) * inv_prior;
		}
		bool improved = false;
		while (!improved && mu < 1e10)
		{
			Mat S = H;
			Vec s = g;
			for (size_t k = 0; k < obs.size(); k++)
			{
				const double h = H_ll[k] * (1 + mu);
				S -= H_pl[k] * H_pl[k].transpose() / h;
				s -= H_pl[k] * g_l[k] / h;
			}
			S.diagonal() *= 1 + mu;
			const Vec dp = -S.ldlt().solve(s);
			if (!dp.allFinite()) break;
			RayFit next = f;
			const Eigen::Vector3d dw = dp.template head<3>();
			if (dw.norm() > 1e-15) next.R = Eigen::AngleAxisd(dw.norm(), dw / dw.norm()).toRotationMatrix() * f.R;
			next.centre = f.centre + P * dp.template tail<M>();
			for (size_t k = 0; k < obs.size(); k++)
				next.depths[k] =
					std::max(kMinDepth, f.depths[k] - (g_l[k] + H_pl[k].dot(dp)) / (H_ll[k] * (1 + mu)));
			next.cost = costOf(cam, next, obs, w);
			if (next.cost < f.cost)
			{
				const double gain = f.cost - next.cost;
				f = std::move(next);
				mu = std::max(1e-9, mu / 3);
				improved = true;
				if (gain < 1e-9 * (1 + f.cost)) return f;
			}
			else
				mu *= 4;
		}
		if (!improved) break;
	}
	return f;
}
}  // namespace

TranslationProfile profileTranslation(
	const PinholeCamera& camera, const Eigen::Isometry3d& T_camera_match, const std::vector<RayObservation>& inliers,
	double pixel_sigma_px, double shift_m)
{
	TranslationProfile profile;
	// Both keypoints' errors: the match point's sideways error (its pixel's,
	// at its depth) is seen at about the same depth from the query camera.
	const double w = 1 / (2 * pixel_sigma_px * pixel_sigma_px);
	RayFit start;
	start.R = T_camera_match.linear();
	start.centre = -(start.R.transpose() * T_camera_match.translation());
	for (const auto& o : inliers) start.depths.push_back(o.depth);
	const RayFit free_fit = minimise<3>(camera, start, inliers, Eigen::Matrix3d::Identity(), w);
	// The shifted fits are feasible points of the free problem: where one
	// lies below the free fit (whose search along a flat valley stopped
	// early), the free optimum is at most that.
	double shifted_cost[3][2];
	double free_cost = free_fit.cost;
	for (int axis = 0; axis < 3; axis++)
		for (int side = 0; side < 2; side++)
		{
			Eigen::Matrix<double, 3, 2> P = Eigen::Matrix<double, 3, 2>::Zero();
			P((axis + 1) % 3, 0) = 1;
			P((axis + 2) % 3, 1) = 1;
			RayFit shifted = free_fit;
			shifted.centre[axis] += (side ? 1 : -1) * shift_m;
			shifted_cost[axis][side] = minimise<2>(camera, shifted, inliers, P, w).cost;
			free_cost = std::min(free_cost, shifted_cost[axis][side]);
		}
	const double variance_factor = varianceFactor(free_cost, 2 * inliers.size());
	profile.least_increase = std::numeric_limits<double>::infinity();
	for (int axis = 0; axis < 3; axis++)
		for (int side = 0; side < 2; side++)
		{
			const double increase = (shifted_cost[axis][side] - free_cost) / variance_factor;
			if (increase < profile.least_increase)
			{
				profile.least_increase = increase;
				profile.axis = axis;
				profile.sign = side ? 1 : -1;
			}
		}
	return profile;
}

}  // namespace placerec
