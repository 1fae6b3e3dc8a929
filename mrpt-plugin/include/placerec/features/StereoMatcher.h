/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/StereoPair.h>
#include <placerec/features/SiftExtractor.h>

#include <Eigen/Core>
#include <vector>

namespace placerec
{
/** A left feature matched in the right image and triangulated. */
struct StereoPoint
{
	size_t left_index;	///< into the left SiftFeatures
	float disparity_px;
	Eigen::Vector3f point_camera;	///< left camera frame (z forward), metres
	Eigen::Vector3f point_vehicle;	///< vehicle frame
	/** Of point_vehicle, to first order: keypoint rows and columns good to
	 * SiftOptions::keypoint_sigma_px in each image (the disparity to
	 * sqrt(2) times that) through the triangulation's Jacobian. */
	Eigen::Matrix3f covariance_vehicle;
};

/** Left SIFT features matched to the right image of a rectified pair along
 * their epipolar line (the same row, within row_tolerance_px), with a
 * disparity in range and Lowe's ratio test, mutual when
 * SiftOptions::stereo_mutual (the default), then triangulated:
 * Z = fx b / d, X = (u - cx) Z / fx, Y = (v - cy) Z / fy. */
std::vector<StereoPoint> matchStereo(
	const StereoPair& pair, const SiftFeatures& left, const SiftFeatures& right, const SiftOptions& options);

}  // namespace placerec
