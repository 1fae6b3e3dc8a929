/* Multi-sensor place recognition (placerec). */
#include <placerec/core/SplitMix64.h>
#include <placerec/verify/ProjectionVerifier.h>

#include "VerificationGates.h"

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace placerec
{
namespace
{
Eigen::Matrix3d skew(const Eigen::Vector3d& v)
{
	Eigen::Matrix3d S;
	S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
	return S;
}

/** Where the query camera sees a match point, for T_match_query = T. */
struct Projection
{
	Eigen::Vector2d pixel;
	Eigen::Vector3d in_camera;
	bool in_front = false;
};

Projection project(
	const PinholeCamera& cam, const Eigen::Isometry3d& T_camera_match, const Eigen::Vector3d& point_match)
{
	Projection p;
	p.in_camera = T_camera_match * point_match;
	p.in_front = p.in_camera.z() > 0.1;
	if (p.in_front)
		p.pixel << cam.fx * p.in_camera.x() / p.in_camera.z() + cam.cx, cam.fy * p.in_camera.y() / p.in_camera.z() + cam.cy;
	return p;
}

/** d(pixel) / d(camera point). */
Eigen::Matrix<double, 2, 3> projectionJacobian(const PinholeCamera& cam, const Eigen::Vector3d& c)
{
	Eigen::Matrix<double, 2, 3> J;
	const double z2 = c.z() * c.z();
	J << cam.fx / c.z(), 0, -cam.fx * c.x() / z2, 0, cam.fy / c.z(), -cam.fy * c.y() / z2;
	return J;
}
}  // namespace

VerificationResult verifyByProjection(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
	const VerificationOptions& o)
{
	VerificationResult res;
	res.matches = pairs.size();
	if (!query.camera || pairs.size() < 4 || pairs.size() < size_t(o.min_inliers))
	{
		res.reason = "too few matches (" + std::to_string(pairs.size()) + ")";
		return res;
	}
	const PinholeCamera& cam = *query.camera;
	Eigen::Isometry3d T_vehicle_camera;
	T_vehicle_camera.matrix() = cam.T_vehicle_camera;
	std::vector<cv::Point3f> object;
	std::vector<cv::Point2f> image;
	for (const auto& [i, j] : pairs)
	{
		const Eigen::Vector3f& X = match.positions[j];
		object.emplace_back(X.x(), X.y(), X.z());
		image.emplace_back(query.pixels[i].x(), query.pixels[i].y());
	}
	const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
	const double thr2 = o.reprojection_threshold_px * o.reprojection_threshold_px;
	auto scoreInliers = [&](const Eigen::Isometry3d& T_cm) {
		std::vector<int> in;
		for (size_t k = 0; k < pairs.size(); k++)
		{
			const Projection p = project(cam, T_cm, match.positions[pairs[k].second].cast<double>());
			if (p.in_front && (p.pixel - query.pixels[pairs[k].first].cast<double>()).squaredNorm() < thr2)
				in.push_back(int(k));
		}
		return in;
	};
	auto toEigen = [](const cv::Mat& rvec, const cv::Mat& tvec) {
		cv::Matx33d R;
		cv::Rodrigues(rvec, R);
		Eigen::Matrix3d Re;
		cv::cv2eigen(R, Re);
		Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
		T.linear() = Re;
		T.translation() << tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2);
		return T;
	};
	auto toQuery = [&](const Eigen::Isometry3d& T_cm) { return Eigen::Isometry3d(T_cm.inverse() * T_vehicle_camera.inverse()); };

	// RANSAC over three-match camera poses (P3P, up to four each), as the
	// 3D-3D verification does over rigid transforms: every supported pose
	// is kept for the rival test.
	SplitMix64 rng{uint64_t(o.seed) * 0x2545F4914F6CDD1Dull + 3};
	std::vector<std::pair<std::vector<int>, Eigen::Isometry3d>> supported;
	std::vector<cv::Mat> rvecs, tvecs;
	for (int it = 0; it < o.ransac_iterations; it++)
	{
		const size_t a = rng.below(pairs.size()), b = rng.below(pairs.size()), c = rng.below(pairs.size());
		if (a == b || b == c || a == c) continue;
		const std::vector<cv::Point3f> ob{object[a], object[b], object[c]};
		const std::vector<cv::Point2f> im{image[a], image[b], image[c]};
		if (cv::norm(cv::Point3f(ob[1] - ob[0]).cross(cv::Point3f(ob[2] - ob[0]))) < 0.5) continue;
		const int n = cv::solveP3P(ob, im, K, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_AP3P);
		for (int k = 0; k < n; k++)
		{
			const Eigen::Isometry3d T = toEigen(rvecs[size_t(k)], tvecs[size_t(k)]);
			auto in = scoreInliers(T);
			if (in.size() >= 4) supported.emplace_back(std::move(in), T);
		}
	}
	if (supported.empty())
	{
		res.reason = "no consistent camera pose";
		return res;
	}
	const auto& winner = *std::max_element(
		supported.begin(), supported.end(), [](const auto& x, const auto& y) { return x.first.size() < y.first.size(); });
	// The best rival: a pose far from the winner's, supported mostly by
	// other matches (the facade one window along).
	{
		std::vector<char> in_winner(pairs.size(), 0);
		for (int k : winner.first) in_winner[size_t(k)] = 1;
		const Eigen::Isometry3d best_query = toQuery(winner.second);
		for (const auto& [in, T] : supported)
		{
			const Eigen::Isometry3d d = best_query.inverse() * toQuery(T);
			if (d.translation().norm() <= o.rival_distance_m &&
				Eigen::AngleAxisd(d.linear()).angle() <= o.rival_angle_deg * M_PI / 180)
				continue;
			size_t shared = 0;
			for (int k : in) shared += size_t(in_winner[size_t(k)]);
			if (3 * shared > in.size()) continue;
			res.rival_inliers = std::max(res.rival_inliers, in.size());
		}
		res.ransac_inliers = winner.first.size();
	}
	// Levenberg-Marquardt on the reprojection error of the inliers,
	// re-scored until the set stops growing.
	cv::Mat rvec, tvec;
	{
		cv::Matx33d R;
		cv::eigen2cv(Eigen::Matrix3d(winner.second.linear()), R);
		cv::Rodrigues(R, rvec);
		tvec = (cv::Mat_<double>(3, 1) << winner.second.translation().x(), winner.second.translation().y(),
				winner.second.translation().z());
	}
	std::vector<int> best = winner.first;
	for (int round = 0; round < 3; round++)
	{
		std::vector<cv::Point3f> ob;
		std::vector<cv::Point2f> im;
		for (int k : best)
		{
			ob.push_back(object[size_t(k)]);
			im.push_back(image[size_t(k)]);
		}
		cv::solvePnPRefineLM(ob, im, K, cv::noArray(), rvec, tvec);
		auto in = scoreInliers(toEigen(rvec, tvec));
		const bool grew = in.size() > best.size();
		if (in.size() >= 4) best = std::move(in);
		if (!grew) break;
	}
	// Gauss-Newton on the reprojection errors weighted by each match's
	// pixel covariance (the keypoint's, and the match point's own error as
	// this camera sees it): a far point's depth error, seen from a few
	// metres aside, moves its projection by pixels and must not pull the
	// pose as a near point does.
	Eigen::Isometry3d T_cm = toEigen(rvec, tvec);
	const double key_var = cam.pixel_sigma_px * cam.pixel_sigma_px;
	auto pixelCovariance = [&](const Eigen::Matrix<double, 2, 3>& Jp, size_t mj) {
		Eigen::Matrix2d S = key_var * Eigen::Matrix2d::Identity();
		if (match.covariances.size() == match.size())
			S += Jp * T_cm.linear() * match.covariances[mj].cast<double>() * T_cm.linear().transpose() * Jp.transpose();
		return S;
	};
	for (int iteration = 0; iteration < 10; iteration++)
	{
		Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
		Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
		for (int k : best)
		{
			const auto& [qi, mj] = pairs[size_t(k)];
			const Eigen::Vector3d X = match.positions[mj].cast<double>();
			const Projection p = project(cam, T_cm, X);
			if (!p.in_front) continue;
			const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, p.in_camera);
			// Perturbing the camera pose on the left: c' = c + dt + dw x c.
			Eigen::Matrix<double, 3, 6> Jc;
			Jc.leftCols<3>().setIdentity();
			Jc.rightCols<3>() = -skew(p.in_camera);
			const Eigen::Matrix<double, 2, 6> J = Jp * Jc;
			const Eigen::Matrix2d W = pixelCovariance(Jp, mj).inverse();
			const Eigen::Vector2d r = p.pixel - query.pixels[qi].cast<double>();
			H += J.transpose() * W * J;
			g += J.transpose() * W * r;
		}
		const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(g);
		if (!step.allFinite()) break;
		Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
		const Eigen::Vector3d w = step.tail<3>();
		if (w.norm() > 1e-12) delta.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
		delta.translation() = step.head<3>();
		T_cm = delta * T_cm;
		if (step.head<3>().norm() < 1e-5 && w.norm() < 1e-7) break;
	}
	{
		// Inliers at the weighted pose: within the reprojection threshold
		// widened by each match's own pixel covariance (chi-square, 2 dof,
		// 99%).
		std::vector<int> in;
		for (size_t k = 0; k < pairs.size(); k++)
		{
			const Eigen::Vector3d X = match.positions[pairs[k].second].cast<double>();
			const Projection p = project(cam, T_cm, X);
			if (!p.in_front) continue;
			const Eigen::Vector2d r = p.pixel - query.pixels[pairs[k].first].cast<double>();
			const Eigen::Matrix2d S = pixelCovariance(projectionJacobian(cam, p.in_camera), pairs[k].second) +
									  (thr2 / 9.21) * Eigen::Matrix2d::Identity();
			if (r.dot(S.inverse() * r) < 9.21) in.push_back(int(k));
		}
		if (in.size() >= best.size()) best = std::move(in);
	}
	auto cameraFromMatch = [&] { return T_cm; };
	const Eigen::Isometry3d T_camera_match = cameraFromMatch();
	// T_match_query: the query's vehicle in the match's vehicle frame.
	const Eigen::Isometry3d T_match_query = toQuery(T_camera_match);
	res.T_match_query = toTPose(T_match_query);
	res.inliers = best.size();
	for (int k : best) res.inlier_pairs.push_back(pairs[size_t(k)]);

	// Information of a left perturbation d of T_match_query: a match point X
	// is seen by the camera at T_camera_match * X, and perturbing
	// T_match_query by exp(d) moves it to T_cv * exp(-d) * T_mv^-1 ... ;
	// to first order c' = c - R_cm (dt + dw x X) with R_cm the rotation of
	// T_camera_match (X in the match frame).
	const Eigen::Matrix3d R_cm = T_camera_match.linear();
	Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
	double sum2 = 0;
	for (int k : best)
	{
		const auto& [qi, mj] = pairs[size_t(k)];
		const Eigen::Vector3d X = match.positions[mj].cast<double>();
		const Projection p = project(cam, T_camera_match, X);
		const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, p.in_camera);
		Eigen::Matrix<double, 3, 6> Jc;
		Jc.leftCols<3>() = -R_cm;
		Jc.rightCols<3>() = R_cm * skew(X);
		const Eigen::Matrix<double, 2, 6> J = Jp * Jc;
		// The pixel's variance: the keypoint's, and the match point's own
		// error as the query camera sees it.
		Eigen::Matrix2d S = key_var * Eigen::Matrix2d::Identity();
		if (match.covariances.size() == match.size())
			S += Jp * R_cm * match.covariances[mj].cast<double>() * R_cm.transpose() * Jp.transpose();
		A += J.transpose() * S.inverse() * J;
		sum2 += (p.pixel - query.pixels[qi].cast<double>()).squaredNorm();
	}
	res.reprojection_rms_px = best.empty() ? 0 : std::sqrt(sum2 / double(best.size()));
	res.information = toMrptInformation(A);
	std::tie(res.translation_sigma_m, res.rotation_sigma_deg) = largestSigmas(A);
	// How much of the image the inliers cover: the spread of their pixels
	// (the 10% to 90% range across the image, as a fraction of its width).
	std::vector<float> xs;
	for (int k : best) xs.push_back(query.pixels[pairs[size_t(k)].first].x());
	std::sort(xs.begin(), xs.end());
	if (!xs.empty()) res.image_spread = double(xs[xs.size() * 9 / 10] - xs[xs.size() / 10]) / (2 * cam.cx);
	applyVerificationGates(res, o, true);
	if (res.accepted)
	{
		char why[160];
		std::snprintf(why, sizeof why, "accepted (2D-3D; sigma %.2f m, %.2f deg; %.2f px; spread %.2f)",
					  res.translation_sigma_m, res.rotation_sigma_deg, res.reprojection_rms_px, res.image_spread);
		res.reason = why;
	}
	return res;
}

}  // namespace placerec
