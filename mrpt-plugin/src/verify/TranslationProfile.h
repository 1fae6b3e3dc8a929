/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>

#include <Eigen/Geometry>

#include <vector>

namespace placerec
{
/** One 2D-3D inlier as the translation profile sees it: the match point as
 * a ray from the match camera with an uncertain depth along it, and where
 * the query camera saw it. */
struct RayObservation
{
	Eigen::Vector3d origin;	 ///< the match camera's centre (match vehicle frame)
	Eigen::Vector3d ray;	 ///< unit direction to the point (match vehicle frame)
	double depth = 0, depth_sigma = 0;	///< along the ray, metres
	Eigen::Vector2d pixel;	 ///< the query keypoint
};

/** How well a 2D-3D pose's translation is pinned down, beyond its
 * linearisation.
 *
 * Why: the information of a 2D-3D fit is linearised at the estimate, where
 * the query camera sits close to the match camera and a far point's depth
 * error projects to nothing. Moved a metre aside, the same depth errors
 * move the projections by pixels, and a rotation plus slightly different
 * depths explain the shift: far points along similar rays (a street's end
 * 40 - 50 m ahead) fit a 2 m sideways error with 2 degrees of yaw as well
 * as the truth, while the linearised sigma says 3 cm (measured on a held-out
 * urban drive). The profile re-fits the rotation, the depths (each within
 * its stereo prior) and the translation across the shift, with the query
 * camera's centre moved `shift_m` along each axis of the match vehicle frame
 * both ways, and reports the least increase of the cost: the likelihood
 * ratio of "the translation is `shift_m` off" against the estimate, scaled
 * by the fit's variance factor (at least 1). */
struct TranslationProfile
{
	/** The least cost increase over the six shifts (chi-square, one dof). */
	double least_increase = 0;
	/** The shift that cost it: the match vehicle frame's axis (0 x forward,
	 * 1 y left, 2 z up) and its sign. */
	int axis = 0, sign = 1;
};

/** The profile of the query camera pose T_camera_match (camera from match
 * vehicle frame) fitted to `inliers`, each keypoint known to
 * `pixel_sigma_px` in both images. */
TranslationProfile profileTranslation(
	const PinholeCamera& camera, const Eigen::Isometry3d& T_camera_match, const std::vector<RayObservation>& inliers,
	double pixel_sigma_px, double shift_m);

}  // namespace placerec
