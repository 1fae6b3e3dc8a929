/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <Eigen/StdVector>

#include <vector>

namespace placerec
{
/** A frame's features as verification needs them: one descriptor per row
 * and the feature's 3-D position in the vehicle frame (stereo-triangulated
 * SIFT, or a VD-LSD salient point). */
struct LocatedFeatures
{
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> descriptors;
	std::vector<Eigen::Vector3f> positions;
	/** Each position's covariance (m^2, vehicle frame), or empty when the
	 * positions are good to [verification] inlier_threshold_m everywhere
	 * (lidar points). Stereo points have one: their depth error grows with
	 * the square of the depth. */
	std::vector<Eigen::Matrix3f, Eigen::aligned_allocator<Eigen::Matrix3f>> covariances;

	size_t size() const { return positions.size(); }
};

}  // namespace placerec
