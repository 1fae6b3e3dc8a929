/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>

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

	size_t size() const { return positions.size(); }
};

}  // namespace placerec
