/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/CMatrixFixed.h>

#include <cmath>

namespace placerec::test
{
/** What the pose graph's default caps leave of a verified loop's
 * information: 5 cm along every axis, 0.2 degrees about every axis. */
inline mrpt::math::CMatrixDouble66 cappedLoopInformation()
{
	mrpt::math::CMatrixDouble66 info;
	info.setZero();
	for (int k = 0; k < 3; k++)
	{
		info(k, k) = 1 / (0.05 * 0.05);
		info(k + 3, k + 3) = 1 / std::pow(0.2 * M_PI / 180, 2);
	}
	return info;
}
}  // namespace placerec::test
