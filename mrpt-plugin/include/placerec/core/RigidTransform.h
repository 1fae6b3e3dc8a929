/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>

#include <Eigen/Geometry>

namespace placerec
{
/** Conversions between MRPT's poses and Eigen's rigid transforms. */
Eigen::Isometry3d toIsometry(const mrpt::math::TPose3D& pose);
mrpt::math::TPose3D toTPose(const Eigen::Isometry3d& T);

}  // namespace placerec
