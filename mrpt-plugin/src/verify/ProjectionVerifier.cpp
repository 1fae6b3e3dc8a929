/* Multi-sensor place recognition (placerec). */
#include <placerec/core/PoseInformation.h>
#include <placerec/core/SplitMix64.h>
#include <placerec/verify/ProjectionVerifier.h>

#include "PinholeProjection.h"
#include "TranslationProfile.h"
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
		p.pixel = pixelOf(cam, p.in_camera);
	return p;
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
		const Eigen::Vector2f& px = query.keypointPixel(i);
		image.emplace_back(px.x(), px.y());
	}
	const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
	const double thr2 = o.reprojection_threshold_px * o.reprojection_threshold_px;
	const double key_var = cam.pixel_sigma_px * cam.pixel_sigma_px;
	const bool match_uncertain = match.covariances.size() == match.size();
	// A match's pixel covariance as the query camera (T_cm) sees it: the
	// keypoint's error, and the match point's own error projected.
	auto pixelCovarianceAt = [&](const Eigen::Isometry3d& T_cm, const Eigen::Matrix<double, 2, 3>& Jp, size_t mj) {
		Eigen::Matrix2d S = key_var * Eigen::Matrix2d::Identity();
		if (match_uncertain)
			S += Jp * T_cm.linear() * match.covariances[mj].cast<double>() * T_cm.linear().transpose() * Jp.transpose();
		return S;
	};
	// A match supports a pose where it reprojects within the threshold,
	// widened by its own pixel covariance (chi-square, 2 dof, 99%): a far
	// point's depth error, seen from a few metres aside, moves its
	// projection by pixels, and a fixed threshold would count the far
	// points for the pose that puts the query camera where the match
	// camera was (their depth errors project to nothing there) and not
	// for the true one. Only matches within ten thresholds are weighed.
	auto supports = [&](const Eigen::Isometry3d& T_cm, size_t k) {
		const Projection p = project(cam, T_cm, match.positions[pairs[k].second].cast<double>());
		if (!p.in_front) return false;
		const Eigen::Vector2d r = p.pixel - query.keypointPixel(pairs[k].first).cast<double>();
		const double r2 = r.squaredNorm();
		if (r2 < thr2) return true;
		if (r2 > 100 * thr2) return false;
		const Eigen::Matrix2d S = pixelCovarianceAt(T_cm, projectionJacobian(cam, p.in_camera), pairs[k].second) +
								  (thr2 / 9.21) * Eigen::Matrix2d::Identity();
		return r.dot(S.inverse() * r) < 9.21;
	};
	auto scoreInliers = [&](const Eigen::Isometry3d& T_cm) {
		std::vector<size_t> in;
		for (size_t k = 0; k < pairs.size(); k++)
			if (supports(T_cm, k)) in.push_back(k);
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
	// T_match_query from the camera's pose in the match frame, and back.
	auto toQuery = [&](const Eigen::Isometry3d& T_cm) { return Eigen::Isometry3d(T_cm.inverse() * T_vehicle_camera.inverse()); };
	auto toCamera = [&](const Eigen::Isometry3d& T_mq) { return Eigen::Isometry3d((T_mq * T_vehicle_camera).inverse()); };

	// RANSAC over three-match camera poses (P3P, up to four each), as the
	// 3D-3D verification does over rigid transforms: every supported pose
	// is kept for the rival test.
	SplitMix64 rng{uint64_t(o.seed) * 0x2545F4914F6CDD1Dull + 3};
	std::vector<SupportedHypothesis> supported;  // T_match_query, as 3D-3D's
	std::vector<cv::Mat> rvecs, tvecs;
	// Both frames are stereo: a sample whose query points are not as far
	// apart as their match points (rigid motions keep distances, within the
	// points' stereo errors) holds a wrong match, and is skipped before P3P
	// is solved: most samples of a wrong candidate's matches, few of a
	// right one's, none of a rival's (a shift by one period of a fence keeps
	// distances too).
	// Image-only query keypoints (guided matches) have no point to compare.
	const bool uncertain = query.covariances.size() == query.size() && match.covariances.size() == match.size();
	auto located = [&](size_t k) { return pairs[k].first < query.size(); };
	std::vector<double> spread2(pairs.size(), 0.0);
	if (uncertain)
		for (size_t k = 0; k < pairs.size(); k++)
			if (located(k))
				spread2[k] = double(query.covariances[pairs[k].first].trace() + match.covariances[pairs[k].second].trace());
	auto keepsDistance = [&](size_t a, size_t b)
	{
		if (!located(a) || !located(b)) return true;
		return keepsRigidDistance(
			query.positions[pairs[a].first].cast<double>(), query.positions[pairs[b].first].cast<double>(),
			match.positions[pairs[a].second].cast<double>(), match.positions[pairs[b].second].cast<double>(),
			spread2[a] + spread2[b], o.inlier_threshold_m);
	};
	// Samples: ransac_iterations at most, and no more than 99.9% confidence
	// of one all-inlier sample needs at the best inlier ratio so far (at
	// least 300, so that a rival has had its chance to be sampled).
	size_t best_support = 0;
	for (int it = 0; it < o.ransac_iterations; it++)
	{
		if (it >= 300 && best_support > 0)
		{
			const double w = double(best_support) / double(pairs.size());
			if (double(it) > std::log(1e-3) / std::log(std::max(1e-12, 1 - w * w * w))) break;
		}
		const size_t a = rng.below(pairs.size()), b = rng.below(pairs.size()), c = rng.below(pairs.size());
		if (a == b || b == c || a == c) continue;
		if (!keepsDistance(a, b) || !keepsDistance(a, c) || !keepsDistance(b, c)) continue;
		const std::vector<cv::Point3f> ob{object[a], object[b], object[c]};
		const std::vector<cv::Point2f> im{image[a], image[b], image[c]};
		if (cv::norm(cv::Point3f(ob[1] - ob[0]).cross(cv::Point3f(ob[2] - ob[0]))) < 0.5) continue;
		const int n = cv::solveP3P(ob, im, K, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_AP3P);
		for (int k = 0; k < n; k++)
		{
			const Eigen::Isometry3d T = toEigen(rvecs[size_t(k)], tvecs[size_t(k)]);
			auto in = scoreInliers(T);
			best_support = std::max(best_support, in.size());
			if (in.size() >= 4) supported.emplace_back(std::move(in), toQuery(T));
		}
	}
	if (supported.empty())
	{
		res.reason = "no consistent camera pose";
		return res;
	}
	const auto& winner = *std::max_element(
		supported.begin(), supported.end(), [](const auto& x, const auto& y) { return x.first.size() < y.first.size(); });
	res.rival_inliers = bestRivalSupport(supported, winner, pairs.size(), o);
	res.ransac_inliers = winner.first.size();
	// Levenberg-Marquardt on the reprojection error of the inliers,
	// re-scored until the set stops growing.
	cv::Mat rvec, tvec;
	{
		const Eigen::Isometry3d T_cm = toCamera(winner.second);
		cv::Matx33d R;
		cv::eigen2cv(Eigen::Matrix3d(T_cm.linear()), R);
		cv::Rodrigues(R, rvec);
		tvec = (cv::Mat_<double>(3, 1) << T_cm.translation().x(), T_cm.translation().y(), T_cm.translation().z());
	}
	std::vector<size_t> best = winner.first;
	for (int round = 0; round < 3; round++)
	{
		std::vector<cv::Point3f> ob;
		std::vector<cv::Point2f> im;
		for (size_t k : best)
		{
			ob.push_back(object[k]);
			im.push_back(image[k]);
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
	auto refineWeighted = [&](const std::vector<size_t>& set) {
		for (int iteration = 0; iteration < 10; iteration++)
		{
			Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
			Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
			for (size_t k : set)
			{
				const auto& [qi, mj] = pairs[k];
				const Eigen::Vector3d X = match.positions[mj].cast<double>();
				const Projection p = project(cam, T_cm, X);
				if (!p.in_front) continue;
				const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, p.in_camera);
				// Perturbing the camera pose on the left: c' = c + dt + dw x c.
				const Eigen::Matrix<double, 2, 6> J = Jp * movedPointJacobian(p.in_camera);
				const Eigen::Matrix2d W = pixelCovarianceAt(T_cm, Jp, mj).inverse();
				const Eigen::Vector2d r = p.pixel - query.keypointPixel(qi).cast<double>();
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
	};
	// Inliers at the weighted pose: supporting it (above); and, both frames
	// being stereo, where the query triangulated the feature too, within
	// both points' covariances of the match point (chi-square, 3 dof,
	// 99.9%). A feature whose stereo depth is wrong in one frame still
	// projects right at the pose it supports, and a near one pins the
	// translation to a wrong pose (measured: a point 1.5 m ahead in one
	// frame, far in the other, held a loop 2 m off the truth). The
	// covariances' scale is the supporting matches' own (their median
	// chi-square over its expected 2.37, at least 1): a frame's stereo can
	// be biased as a whole (measured: every point 10 m ahead 0.85 m
	// further in one frame than in the other, 25 - 75 chi-square), which
	// says nothing against any one feature.
	// An image-only query keypoint has no triangulation to agree with: its
	// reprojection is the whole test.
	auto consistentInliers = [&]() {
		std::vector<size_t> in;
		for (size_t k = 0; k < pairs.size(); k++)
			if (supports(T_cm, k)) in.push_back(k);
		if (!uncertain || in.empty()) return in;
		const Eigen::Isometry3d T_mq = toQuery(T_cm);
		std::vector<double> chi2;
		for (size_t k : in)
		{
			if (!located(k))
			{
				chi2.push_back(-1);
				continue;
			}
			const auto& [qi, mj] = pairs[k];
			const Eigen::Vector3d d = T_mq * query.positions[qi].cast<double>() - match.positions[mj].cast<double>();
			const Eigen::Matrix3d C = match.covariances[mj].cast<double>() +
									  T_mq.linear() * query.covariances[qi].cast<double>() * T_mq.linear().transpose();
			chi2.push_back(d.dot(C.ldlt().solve(d)));
		}
		std::vector<double> sorted;
		for (double c : chi2)
			if (c >= 0) sorted.push_back(c);
		double scale = 1.0;
		if (!sorted.empty())
		{
			std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
			scale = std::max(1.0, sorted[sorted.size() / 2] / 2.37);
		}
		std::vector<size_t> consistent;
		for (size_t n = 0; n < in.size(); n++)
			if (chi2[n] < 16.27 * scale) consistent.push_back(in[n]);
		return consistent;
	};
	refineWeighted(best);
	for (int round = 0; round < 3; round++)
	{
		std::vector<size_t> in = consistentInliers();
		if (in == best) break;
		best = std::move(in);
		if (best.size() < 4) break;
		refineWeighted(best);
	}
	const Eigen::Isometry3d& T_camera_match = T_cm;
	// T_match_query: the query's vehicle in the match's vehicle frame.
	const Eigen::Isometry3d T_match_query = toQuery(T_camera_match);
	res.T_match_query = toTPose(T_match_query);
	res.inliers = best.size();
	for (size_t k : best) res.inlier_pairs.push_back(pairs[k]);

	// Information of a left perturbation d of T_match_query: a match point X
	// is seen by the camera at T_camera_match * X, and perturbing
	// T_match_query by exp(d) moves it to T_cv * exp(-d) * T_mv^-1 ... ;
	// to first order c' = c - R_cm (dt + dw x X) with R_cm the rotation of
	// T_camera_match (X in the match frame).
	const Eigen::Matrix3d R_cm = T_camera_match.linear();
	Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
	double sum2 = 0, whitened = 0;
	for (size_t k : best)
	{
		const auto& [qi, mj] = pairs[k];
		const Eigen::Vector3d X = match.positions[mj].cast<double>();
		const Projection p = project(cam, T_camera_match, X);
		const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, p.in_camera);
		Eigen::Matrix<double, 3, 6> Jc;
		Jc.leftCols<3>() = -R_cm;
		Jc.rightCols<3>() = R_cm * skew(X);
		const Eigen::Matrix<double, 2, 6> J = Jp * Jc;
		const Eigen::Matrix2d W = pixelCovarianceAt(T_cm, Jp, mj).inverse();
		A += J.transpose() * W * J;
		const Eigen::Vector2d r = p.pixel - query.keypointPixel(qi).cast<double>();
		sum2 += r.squaredNorm();
		whitened += r.dot(W * r);
	}
	res.reprojection_rms_px = best.empty() ? 0 : std::sqrt(sum2 / double(best.size()));
	// The loop's information, scaled down by the fit's variance factor when
	// the reprojections miss by more than their covariances allow; the
	// gates below judge the covariances' own sigmas, as they always have.
	res.information = mrptLoopInformation(A / varianceFactor(whitened, 2 * best.size()), T_match_query);
	std::tie(res.translation_sigma_m, res.rotation_sigma_deg) = largestSigmas(A);
	applyVerificationGates(res, o, true);
	if (res.accepted && o.translation_profile_m > 0 && uncertain)
	{
		const Eigen::Isometry3d T_vehicle_match_camera = match.camera ? Eigen::Isometry3d(match.camera->T_vehicle_camera)
																	  : T_vehicle_camera;
		const Eigen::Vector3d origin = T_vehicle_match_camera.translation();
		std::vector<RayObservation> rays;
		for (size_t k : best)
		{
			const auto& [qi, mj] = pairs[k];
			RayObservation r;
			r.origin = origin;
			const Eigen::Vector3d to_point = match.positions[mj].cast<double>() - origin;
			r.depth = to_point.norm();
			r.ray = to_point / r.depth;
			r.depth_sigma = std::sqrt(std::max(1e-8, r.ray.dot(match.covariances[mj].cast<double>() * r.ray)));
			r.pixel = query.keypointPixel(qi).cast<double>();
			rays.push_back(r);
		}
		const TranslationProfile profile =
			profileTranslation(cam, T_camera_match, rays, cam.pixel_sigma_px, o.translation_profile_m);
		if (profile.least_increase < o.translation_profile_chi2)
		{
			res.accepted = false;
			char why[200];
			std::snprintf(why, sizeof why,
						  "translation undetermined (a %.1f m shift along %c%c fits within chi2 %.1f < %.1f)",
						  o.translation_profile_m, profile.sign > 0 ? '+' : '-', "xyz"[profile.axis],
						  profile.least_increase, o.translation_profile_chi2);
			res.reason = why;
			return res;
		}
	}
	if (res.accepted)
	{
		char why[160];
		std::snprintf(why, sizeof why, "accepted (2D-3D; sigma %.2f m, %.2f deg; %.2f px)", res.translation_sigma_m,
					  res.rotation_sigma_deg, res.reprojection_rms_px);
		res.reason = why;
	}
	return res;
}

}  // namespace placerec
