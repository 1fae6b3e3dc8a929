/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/NearestTwo.h>
#include <placerec/core/PoseInformation.h>
#include <placerec/core/SplitMix64.h>
#include <placerec/verify/GeometricVerifier.h>
#include <placerec/verify/ProjectionVerifier.h>

#include "DescriptorDistances.h"
#include "MatchesAtPose.h"
#include "NearestInRows.h"
#include "SlideRival.h"
#include "TwoWayAgreement.h"
#include "VerificationGates.h"

#include <Eigen/Geometry>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <tuple>

namespace placerec
{
namespace
{
void appendRatioTestMatches(
	const DescriptorMatrix& qd, const DescriptorMatrix& md, double ratio, bool mutual,
	std::vector<std::pair<size_t, size_t>>& out)
{
	const Eigen::Index nq = qd.rows(), nm = md.rows();
	if (nq == 0 || nm < 2) return;
	// Row-major: both scans below run along rows, in memory order.
	detail::DistanceRows d;
	detail::squaredDistances(qd, md, d);
	// Each match feature's nearest query feature (the first of equals).
	std::vector<Eigen::Index> best_of_match;
	if (mutual) detail::nearestRowOfColumns(d, best_of_match);
	std::vector<NearestTwo> nearest;
	detail::nearestTwoOfRows(d, nearest);
	const float r2 = float(ratio * ratio);
	for (Eigen::Index i = 0; i < nq; i++)
	{
		const NearestTwo& n = nearest[size_t(i)];
		if (!n.found() || !(n.best < r2 * n.second)) continue;
		const Eigen::Index arg = Eigen::Index(n.arg);
		if (mutual && best_of_match[size_t(arg)] != i) continue;
		out.emplace_back(size_t(i), size_t(arg));
	}
}
}  // namespace

std::vector<std::pair<size_t, size_t>> matchDescriptors(
	const LocatedFeatures& q, const LocatedFeatures& m, double ratio, bool mutual)
{
	std::vector<std::pair<size_t, size_t>> out;
	appendRatioTestMatches(q.descriptors, m.descriptors, ratio, mutual, out);
	const bool both_have_second = q.second_descriptors.rows() == q.descriptors.rows() &&
								  m.second_descriptors.rows() == m.descriptors.rows() &&
								  q.second_descriptors.cols() > 0 &&
								  q.second_descriptors.cols() == m.second_descriptors.cols();
	if (!both_have_second) return out;
	appendRatioTestMatches(q.second_descriptors, m.second_descriptors, ratio, mutual, out);
	std::sort(out.begin(), out.end());
	out.erase(std::unique(out.begin(), out.end()), out.end());
	return out;
}

Eigen::Isometry3d fitRigidTransform(const std::vector<Eigen::Vector3d>& q, const std::vector<Eigen::Vector3d>& m)
{
	return fitRigidTransform(q, m, std::vector<double>(q.size(), 1.0));
}

Eigen::Isometry3d fitRigidTransform(
	const std::vector<Eigen::Vector3d>& q, const std::vector<Eigen::Vector3d>& m, const std::vector<double>& w)
{
	const size_t n = q.size();
	Eigen::Vector3d cq = Eigen::Vector3d::Zero(), cm = Eigen::Vector3d::Zero();
	double total = 0;
	for (size_t i = 0; i < n; i++)
	{
		cq += w[i] * q[i];
		cm += w[i] * m[i];
		total += w[i];
	}
	cq /= total;
	cm /= total;
	Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
	for (size_t i = 0; i < n; i++) H += w[i] * (q[i] - cq) * (m[i] - cm).transpose();
	const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
	Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
	// A reflection is the best orthogonal fit of degenerate or mirrored
	// sets; flip the weakest axis to stay a rotation.
	if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
	const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = R;
	T.translation() = cm - R * cq;
	return T;
}

Eigen::Matrix<double, 3, 6> movedPointJacobian(const Eigen::Vector3d& p)
{
	Eigen::Matrix<double, 3, 6> J;
	J.leftCols<3>().setIdentity();
	J.rightCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
	return J;
}

namespace
{
/** The information of the pose from point-to-point residuals: J^T J /
 * sigma^2 (movedPointJacobian), in MRPT's convention for T. */
mrpt::math::CMatrixDouble66 informationOf(
	const std::vector<Eigen::Vector3d>& moved, double variance, const Eigen::Isometry3d& T)
{
	Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
	for (const auto& p : moved)
	{
		const Eigen::Matrix<double, 3, 6> J = movedPointJacobian(p);
		A += J.transpose() * J;
	}
	return mrptLoopInformation(A / variance, T);
}

/** The information of the pose from points with covariances: sum of
 * J^T W J, W = S^-1 the match's residual weight (S: both points' errors
 * and the inlier floor), in (translation, rotation vector) order. A far
 * stereo point fixes little along its ray; many of them along similar rays
 * leave the pose undetermined along the rays, which this shows and the
 * residual alone does not. */
Eigen::Matrix<double, 6, 6> weightedInformation(
	const std::vector<Eigen::Vector3d>& moved, const std::vector<Eigen::Matrix3d>& residual_weights)
{
	Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
	for (size_t k = 0; k < moved.size(); k++)
	{
		const Eigen::Matrix<double, 3, 6> J = movedPointJacobian(moved[k]);
		A += J.transpose() * residual_weights[k] * J;
	}
	return A;
}
}  // namespace

std::pair<double, double> largestSigmas(const Eigen::Matrix<double, 6, 6>& information)
{
	const Eigen::Matrix<double, 6, 6> C = information.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> t(C.topLeftCorner<3, 3>()), r(C.bottomRightCorner<3, 3>());
	return {std::sqrt(std::max(0.0, t.eigenvalues()(2))), std::sqrt(std::max(0.0, r.eigenvalues()(2))) * 180 / M_PI};
}

size_t bestRivalSupport(
	const std::vector<SupportedHypothesis>& supported, const SupportedHypothesis& winner, size_t matches,
	const VerificationOptions& o)
{
	std::vector<char> in_winner(matches, 0);
	for (size_t k : winner.first) in_winner[k] = 1;
	size_t rival = 0;
	for (const auto& [in, T] : supported)
	{
		const Eigen::Isometry3d d = winner.second.inverse() * T;
		if (d.translation().norm() <= o.rival_distance_m &&
			Eigen::AngleAxisd(d.linear()).angle() <= o.rival_angle_deg * M_PI / 180)
			continue;
		size_t shared = 0;
		for (size_t k : in) shared += size_t(in_winner[k]);
		if (3 * shared > in.size()) continue;
		rival = std::max(rival, in.size());
	}
	return rival;
}

void applyVerificationGates(VerificationResult& res, const VerificationOptions& o, bool uncertain)
{
	const auto& p = res.T_match_query;
	const double translation = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
	if (res.inliers < size_t(o.min_inliers))
		res.reason = "too few inliers (" + std::to_string(res.inliers) + " < " + std::to_string(o.min_inliers) + ")";
	else if (double(res.rival_inliers) >= o.max_rival_ratio * double(res.ransac_inliers))
		res.reason = "ambiguous (a transform " + std::to_string(int(o.rival_distance_m)) + "+ m away has " +
					 std::to_string(res.rival_inliers) + " inliers, the best " + std::to_string(res.ransac_inliers) + ")";
	else if (double(res.inliers) < o.min_inlier_ratio * double(res.matches))
		res.reason = "inlier ratio too low (" + std::to_string(res.inliers) + " of " + std::to_string(res.matches) + ")";
	else if (translation > o.max_translation_m)
		res.reason = "translation too large (" + std::to_string(translation) + " m)";
	else if (std::abs(p.roll) * 180 / M_PI > o.max_roll_deg)
		res.reason = "roll too large (" + std::to_string(p.roll * 180 / M_PI) + " deg)";
	else if (std::abs(p.pitch) * 180 / M_PI > o.max_pitch_deg)
		res.reason = "pitch too large (" + std::to_string(p.pitch * 180 / M_PI) + " deg)";
	else if (uncertain && (res.translation_sigma_m > o.max_translation_sigma_m ||
						   res.rotation_sigma_deg > o.max_rotation_sigma_deg))
	{
		char why[120];
		std::snprintf(why, sizeof why, "transform undetermined (sigma %.2f m, %.2f deg)", res.translation_sigma_m,
					  res.rotation_sigma_deg);
		res.reason = why;
	}
	else
	{
		res.accepted = true;
		char why[120];
		std::snprintf(why, sizeof why, "accepted (sigma %.2f m, %.2f deg)", res.translation_sigma_m, res.rotation_sigma_deg);
		res.reason = uncertain ? std::string(why) : std::string("accepted");
	}
}

VerificationResult GeometricVerifier::verify(const LocatedFeatures& query, const LocatedFeatures& match) const
{
	const auto pairs = matchDescriptors(query, match, m_opts.ratio, m_opts.mutual);
	const bool projectable = query.camera && query.pixels.size() == query.size();
	if (!projectable || m_opts.stereo_verification == StereoVerification::Points)
		return verifyPoints(query, match, pairs);
	std::vector<std::pair<size_t, size_t>> used;
	VerificationResult projected = verifyGuided(query, match, pairs, used);
	if (projected.accepted) confirmTheOtherWay(projected, query, match, used);
	if (projected.accepted) rejectIfASlideExplainsAsMuch(projected, query, match);
	if (m_opts.stereo_verification == StereoVerification::Projection || projected.accepted) return projected;
	return verifyPoints(query, match, pairs);
}

VerificationResult GeometricVerifier::verifyGuided(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
	std::vector<std::pair<size_t, size_t>>& used) const
{
	used = pairs;
	VerificationResult first = verifyByProjection(query, match, pairs, m_opts);
	if (first.accepted || m_opts.guided_min_inliers <= 0 || first.inliers < size_t(m_opts.guided_min_inliers) ||
		first.inliers >= size_t(m_opts.min_inliers))
		return first;
	const auto guided = matchesAtPose(query, match, toIsometry(first.T_match_query), m_opts);
	// Fewer than min_inliers found at the pose: the larger set could not
	// pass either, and a second RANSAC is the verification's largest cost.
	if (guided.size() < size_t(m_opts.min_inliers)) return first;
	used = withNewPairs(guided, pairs);
	VerificationResult again = verifyByProjection(query, match, used, m_opts);
	again.guided_matches = guided.size();
	again.reason += " (guided: " + std::to_string(guided.size()) + " matches at the first pose's " +
					std::to_string(first.inliers) + " inliers)";
	return again;
}

void GeometricVerifier::rejectIfASlideExplainsAsMuch(
	VerificationResult& res, const LocatedFeatures& query, const LocatedFeatures& match) const
{
	const ImageSlideRival rival = strongestSlideRival(query, match, toIsometry(res.T_match_query), m_opts);
	if (rival.slide_m == 0) return;
	char why[160];
	std::snprintf(why, sizeof why, "%zu guided matches at the pose, %zu slid %+.0f m", rival.at_pose, rival.at_rival,
				  rival.slide_m);
	// Too few of the pose's matches move with a slide: the features do not
	// place the query along the road to metres (far points, and near ones
	// whose depth is uncertain along the line a slide moves them on), and
	// a look-alike one period along fits them as well.
	if (rival.at_pose < size_t(std::max(0, m_opts.image_rival_min_matches)))
	{
		res.accepted = false;
		res.reason = std::string("undetermined along the road (") + why + ")";
		return;
	}
	if (double(rival.at_rival) >= (1 - m_opts.image_rival_margin) * double(rival.at_pose))
	{
		res.accepted = false;
		res.reason = std::string("ambiguous along the road (") + why + ")";
		return;
	}
	res.reason += std::string("; ") + why;
}

void GeometricVerifier::confirmTheOtherWay(VerificationResult& forward, const LocatedFeatures& query,
										   const LocatedFeatures& match,
										   const std::vector<std::pair<size_t, size_t>>& pairs) const
{
	if (m_opts.two_way_tolerance_m <= 0 || !match.camera || match.pixels.size() != match.size()) return;
	// The other way needs the query's points: its image-only keypoints'
	// matches are left out, and its own guided matching looks among the
	// match's image-only keypoints.
	std::vector<std::pair<size_t, size_t>> swapped, used;
	swapped.reserve(pairs.size());
	for (const auto& [i, j] : pairs)
		if (i < query.size()) swapped.emplace_back(j, i);
	const VerificationResult back = verifyGuided(match, query, swapped, used);
	char why[200];
	if (!back.accepted)
	{
		forward.accepted = false;
		forward.reason = "not verified the other way: " + back.reason;
		return;
	}
	// forward: the query in the match's frame; back: the match in the
	// query's. Their product is the identity when the two ways agree.
	const TwoWayAgreement two = compareTwoWays(
		toIsometry(forward.T_match_query), forward.information, toIsometry(back.T_match_query), back.information);
	const bool close = two.apart_m <= m_opts.two_way_tolerance_m && two.apart_deg <= m_opts.two_way_tolerance_deg;
	const bool within_caps = two.apart_m <= m_opts.two_way_max_m && two.apart_deg <= m_opts.two_way_max_deg;
	if (!close && !within_caps)
	{
		forward.accepted = false;
		std::snprintf(why, sizeof why, "the two ways disagree (%.2f m, %.2f deg apart, chi2 %.1f)", two.apart_m,
					  two.apart_deg, two.squared_mahalanobis);
		forward.reason = why;
		return;
	}
	std::snprintf(why, sizeof why, "; the other way %.2f m, %.2f deg apart, chi2 %.1f", two.apart_m, two.apart_deg,
				  two.squared_mahalanobis);
	forward.reason += why;
	if (close) return;
	// Farther apart than the tolerance, within the caps: neither way is
	// the better guess, the pose half way is, and its information says how
	// far apart they were. (The chi2 is reported, not gated on: the ways'
	// informations are overconfident, true loops' gaps measure 10 - 900.)
	forward.T_match_query = toTPose(two.mean);
	forward.information = two.mean_information;
	forward.reason += ": the pose half way kept";
}

VerificationResult GeometricVerifier::verifyPoints(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs) const
{
	VerificationResult res;
	res.matches = pairs.size();
	if (pairs.size() < 3 || pairs.size() < size_t(m_opts.min_inliers))
	{
		res.reason = "too few matches (" + std::to_string(pairs.size()) + ")";
		return res;
	}
	std::vector<Eigen::Vector3d> q, m;
	for (const auto& [i, j] : pairs)
	{
		q.push_back(query.positions[i].cast<double>());
		m.push_back(match.positions[j].cast<double>());
	}
	const double thr = m_opts.inlier_threshold_m, thr2 = thr * thr;
	// Stereo points carry covariances: a match is an inlier when its residual
	// is within the 99% ellipsoid of the two points' errors (chi-square, 3
	// degrees of freedom) widened by the plain threshold's sphere, so a far
	// point may be off along its ray but not across it. Points without
	// covariances keep the plain distance test.
	const bool uncertain = query.covariances.size() == query.size() && match.covariances.size() == match.size();
	constexpr double kChi2 = 11.345;
	const double floor_variance = thr2 / kChi2;
	std::vector<Eigen::Matrix3d> cq, cm;
	std::vector<double> spread2, weight;	// per match: summed variance; least-squares weight
	for (const auto& [i, j] : pairs)
	{
		cq.push_back(uncertain ? Eigen::Matrix3d(query.covariances[i].cast<double>()) : Eigen::Matrix3d::Zero());
		cm.push_back(uncertain ? Eigen::Matrix3d(match.covariances[j].cast<double>()) : Eigen::Matrix3d::Zero());
		spread2.push_back(cq.back().trace() + cm.back().trace());
		weight.push_back(1.0 / (spread2.back() + 3 * floor_variance));
	}
	auto isInlier = [&](const Eigen::Isometry3d& T, size_t k)
	{
		const Eigen::Vector3d d = T * q[k] - m[k];
		if (!uncertain) return d.squaredNorm() < thr2;
		const Eigen::Matrix3d S =
			T.linear() * cq[k] * T.linear().transpose() + cm[k] + floor_variance * Eigen::Matrix3d::Identity();
		return d.dot(S.inverse() * d) < kChi2;
	};
	auto inliersOf = [&](const Eigen::Isometry3d& T)
	{
		std::vector<size_t> in;
		for (size_t k = 0; k < q.size(); k++)
			if (isInlier(T, k)) in.push_back(k);
		return in;
	};
	// Rigid motions keep distances: a cheap rejection of mismatches, as
	// loose as the two pairs' errors.
	auto keepsDistance = [&](size_t a, size_t b)
	{ return keepsRigidDistance(q[a], q[b], m[a], m[b], spread2[a] + spread2[b], thr); };

	// RANSAC: three distinct matches, spread out (a thin triangle fixes no
	// rotation), give a hypothesis; the one most matches support wins.
	SplitMix64 rng{uint64_t(m_opts.seed) * 0x2545F4914F6CDD1Dull + 1};
	// Every hypothesis with support: the best one, and its best rival.
	std::vector<SupportedHypothesis> supported;
	for (int it = 0; it < m_opts.ransac_iterations; it++)
	{
		const size_t a = rng.below(q.size()), b = rng.below(q.size()), c = rng.below(q.size());
		if (a == b || b == c || a == c) continue;
		const double area = (q[b] - q[a]).cross(q[c] - q[a]).norm();
		if (area < 0.5) continue;
		if (!keepsDistance(a, b) || !keepsDistance(a, c)) continue;
		const auto T = fitRigidTransform({q[a], q[b], q[c]}, {m[a], m[b], m[c]});
		auto in = inliersOf(T);
		if (in.size() >= 3) supported.emplace_back(std::move(in), T);
	}
	if (supported.empty())
	{
		res.reason = "no consistent rigid transform";
		return res;
	}
	// The first of the most supported, as RANSAC's order found it.
	const auto& winner = *std::max_element(
		supported.begin(), supported.end(), [](const auto& a, const auto& b) { return a.first.size() < b.first.size(); });
	std::vector<size_t> best = winner.first;
	res.rival_inliers = bestRivalSupport(supported, winner, q.size(), m_opts);
	res.ransac_inliers = winner.first.size();
	// Least squares on the inliers, re-scored until the set stops growing.
	Eigen::Isometry3d T;
	for (int round = 0; round < 5; round++)
	{
		std::vector<Eigen::Vector3d> qi, mi;
		std::vector<double> wi;
		for (size_t k : best)
		{
			qi.push_back(q[k]);
			mi.push_back(m[k]);
			wi.push_back(weight[k]);
		}
		// Weighted by each match's certainty: a far stereo point's depth must
		// not pull the fit as far as it is off.
		T = uncertain ? fitRigidTransform(qi, mi, wi) : fitRigidTransform(qi, mi);
		auto in = inliersOf(T);
		if (in.size() <= best.size())
		{
			if (in.size() == best.size()) best = std::move(in);
			break;
		}
		best = std::move(in);
	}
	res.inliers = best.size();
	for (size_t k : best) res.inlier_pairs.push_back(pairs[k]);
	res.T_match_query = toTPose(T);
	// The residual: RMS over the inliers, weighted as the fit was (a far
	// stereo point's metres along its ray are expected, not a misfit).
	double sum2 = 0, total_weight = 0;
	std::vector<Eigen::Vector3d> moved;
	for (size_t k : best)
	{
		const double w = uncertain ? weight[k] : 1.0;
		moved.push_back(T * q[k]);
		sum2 += w * (moved.back() - m[k]).squaredNorm();
		total_weight += w;
	}
	const double mean2 = sum2 / total_weight;
	res.residual_m = std::sqrt(mean2);
	if (uncertain)
	{
		std::vector<Eigen::Matrix3d> W;
		for (size_t k : best)
			W.push_back((T.linear() * cq[k] * T.linear().transpose() + cm[k] +
						 floor_variance * Eigen::Matrix3d::Identity())
							.inverse());
		const Eigen::Matrix<double, 6, 6> A = weightedInformation(moved, W);
		// Scaled down by the fit's variance factor when the inliers miss by
		// more than their covariances allow (the gates judge A's own sigmas).
		double whitened = 0;
		for (size_t k = 0; k < best.size(); k++)
		{
			const Eigen::Vector3d d = moved[k] - m[best[k]];
			whitened += d.dot(W[k] * d);
		}
		res.information = mrptLoopInformation(A / varianceFactor(whitened, 3 * best.size()), T);
		std::tie(res.translation_sigma_m, res.rotation_sigma_deg) = largestSigmas(A);
	}
	else
		// Per-axis variance of the residuals, floored at 1 cm so that a
		// perfect fit does not claim infinite certainty.
		res.information = informationOf(moved, std::max(mean2 / 3.0, 1e-4), T);

	applyVerificationGates(res, m_opts, uncertain);
	return res;
}

}  // namespace placerec
