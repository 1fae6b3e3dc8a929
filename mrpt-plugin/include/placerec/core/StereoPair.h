/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>

#include <opencv2/core/mat.hpp>
#include <string>

namespace placerec
{
/** A rectified stereo pair: both images share the intrinsics below and the
 * right camera sits `baseline_m` along the left camera's +x axis, so a scene
 * point at depth Z appears with disparity fx * baseline_m / Z on the same row.
 *
 * Frames: `left_camera_pose_on_vehicle` is the left (rectified) camera's pose
 * in the vehicle frame, MRPT camera convention (z forward, x right, y down). */
struct StereoPair
{
	cv::Mat left, right;
	double fx = 0, fy = 0, cx = 0, cy = 0;
	double baseline_m = 0;
	mrpt::math::TPose3D left_camera_pose_on_vehicle;
	double timestamp_s = 0;
	std::string sensor_label;
	/** True when the source pair was rectified here from its calibration. */
	bool rectified_here = false;

	bool empty() const { return left.empty(); }
};

}  // namespace placerec
