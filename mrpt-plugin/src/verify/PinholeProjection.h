/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>

#include <Eigen/Core>

namespace placerec
{
/** The pixel where a pinhole camera sees a point c of its own frame
 * (z forward; c.z() > 0). */
inline Eigen::Vector2d pixelOf(const PinholeCamera& cam, const Eigen::Vector3d& c)
{
	return {cam.fx * c.x() / c.z() + cam.cx, cam.fy * c.y() / c.z() + cam.cy};
}

/** d(pixelOf) / d(c). */
inline Eigen::Matrix<double, 2, 3> projectionJacobian(const PinholeCamera& cam, const Eigen::Vector3d& c)
{
	Eigen::Matrix<double, 2, 3> J;
	const double z2 = c.z() * c.z();
	J << cam.fx / c.z(), 0, -cam.fx * c.x() / z2, 0, cam.fy / c.z(), -cam.fy * c.y() / z2;
	return J;
}

/** The cross-product matrix: skew(v) * u = v x u. */
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v)
{
	Eigen::Matrix3d S;
	S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
	return S;
}

}  // namespace placerec
