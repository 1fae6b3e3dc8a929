/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/TPose3D.h>
#include <placerec/core/RigidTransform.h>
#include <placerec/features/LocatedFeatures.h>
#include <placerec/verify/VerificationOptions.h>

#include <string>
#include <vector>

namespace placerec
{
/** The outcome of verifying a tentative loop between a query frame and a
 * matched frame. */
struct VerificationResult
{
	bool accepted = false;
	/** Why: "accepted", or the first gate that failed. */
	std::string reason;
	/** The query's vehicle frame in the match's vehicle frame. */
	mrpt::math::TPose3D T_match_query;
	size_t matches = 0, inliers = 0;
	/** The inlier matches: (query, match) indices into the located features. */
	std::vector<std::pair<size_t, size_t>> inlier_pairs;
	/** RANSAC's support of the best hypothesis, and of the best rival: the
	 * most supported hypothesis farther than rival_distance_m or
	 * rival_angle_deg from it whose inliers are mostly (two thirds) other
	 * matches than the best one's. */
	size_t ransac_inliers = 0, rival_inliers = 0;
	/** Stereo loops verified again with guided matches
	 * (VerificationOptions::guided_min_inliers): how many guided matching
	 * found at the first pose; 0 when it did not run. */
	size_t guided_matches = 0;
	/** RMS distance of the inliers after the least-squares fit, metres
	 * (3D-3D), or their RMS reprojection error, pixels (2D-3D). */
	double residual_m = 0, reprojection_rms_px = 0;
	/** Of T_match_query, in MRPT's optimiser's convention
	 * (core/PoseInformation.h): the Gauss-Newton information of the inliers' point-to-point residuals,
	 * scaled by their measured variance; for points with covariances
	 * (stereo), the sum of J^T S^-1 J over the inliers, S their residual's
	 * covariance. */
	mrpt::math::CMatrixDouble66 information;
	/** Points with covariances (stereo): one sigma of the transform along
	 * its least determined translation and rotation directions, from that
	 * information (0 for points without covariances). */
	double translation_sigma_m = 0, rotation_sigma_deg = 0;
};

/** One sigma along the least determined translation and rotation
 * directions of a pose's 6x6 information (translation, rotation order). */
std::pair<double, double> largestSigmas(const Eigen::Matrix<double, 6, 6>& information);

/** Feature matches between two frames: mutual nearest neighbours in
 * descriptor space passing Lowe's ratio test, by each descriptor the two
 * frames both have (LocatedFeatures::second_descriptors), without repeats.
 * Pairs (query, match), sorted. */
std::vector<std::pair<size_t, size_t>> matchDescriptors(
	const LocatedFeatures& query, const LocatedFeatures& match, double ratio, bool mutual);

/** The rigid transform T minimising sum |T q_i - m_i|^2 (Horn / Umeyama,
 * closed form, no scale). Needs three or more non-collinear pairs. */
Eigen::Isometry3d fitRigidTransform(const std::vector<Eigen::Vector3d>& query, const std::vector<Eigen::Vector3d>& match);
/** The same, each pair weighted (weighted centroids and cross-covariance). */
Eigen::Isometry3d fitRigidTransform(
	const std::vector<Eigen::Vector3d>& query, const std::vector<Eigen::Vector3d>& match,
	const std::vector<double>& weights);

/** Verifies a tentative loop (the paper's section III-B): ratio-test
 * matches, RANSAC over three-match rigid hypotheses scored by their
 * supporting matches, a least-squares fit on the best one's inliers
 * (iterated while the inlier set grows), then the gates: enough inliers,
 * a plausible translation, roll and pitch, and no rival: a periodic scene
 * (fence posts, an avenue of trees, a row of identical windows) supports a
 * transform shifted by one period almost as well as the right one, and
 * then neither can be trusted. Deterministic for a seed. */
class GeometricVerifier
{
   public:
	explicit GeometricVerifier(VerificationOptions options) : m_opts(std::move(options)) {}

	/** Stereo features with their pixels (LocatedFeatures::pixels) are
	 * verified as VerificationOptions::stereo_verification says: by their
	 * 3-D points, by projecting the match's points into the query's image
	 * (ProjectionVerifier.h), or by projection where it accepts and the
	 * points otherwise. */
	VerificationResult verify(const LocatedFeatures& query, const LocatedFeatures& match) const;

	const VerificationOptions& options() const { return m_opts; }

   private:
	/** 3D-3D: RANSAC over rigid transforms of the matched points. */
	VerificationResult verifyPoints(
		const LocatedFeatures& query, const LocatedFeatures& match,
		const std::vector<std::pair<size_t, size_t>>& pairs) const;
	/** 2D-3D (verifyByProjection); when its pose has at least
	 * guided_min_inliers but fewer than min_inliers inliers and guided
	 * matching (src/verify/MatchesAtPose.h) finds at least min_inliers
	 * matches at that pose, again with those added. `used`: the matches of
	 * the result. */
	VerificationResult verifyGuided(
		const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& pairs,
		std::vector<std::pair<size_t, size_t>>& used) const;
	/** A stereo loop's pose against the same pose slid along the road
	 * (strongestSlideRival): rejected when the slide explains about as
	 * much of the scene. */
	void rejectIfASlideExplainsAsMuch(
		VerificationResult& res, const LocatedFeatures& query, const LocatedFeatures& match) const;
	/** 2D-3D the other way (two_way_tolerance_m): rejects `forward` when the
	 * match's features do not verify against the query's points, or put
	 * the pose elsewhere. */
	void confirmTheOtherWay(VerificationResult& forward, const LocatedFeatures& query, const LocatedFeatures& match,
							const std::vector<std::pair<size_t, size_t>>& pairs) const;

	VerificationOptions m_opts;
};

}  // namespace placerec
