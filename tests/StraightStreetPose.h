/* Multi-sensor place recognition (placerec). */
#pragma once

#include <gtest/gtest.h>
#include <mrpt/math/TPose3D.h>
#include <placerec/sim/World.h>

#include <cmath>

namespace placerec::test
{
/** In the right-hand lane, 8 m into the world's longest straight street,
 * facing along it: open road ahead for a few tens of metres. */
inline mrpt::math::TPose3D onAStraightStreet(const sim::World& w)
{
	const sim::Street* best = nullptr;
	for (const sim::Street& s : w.network.streets)
		if (s.points.size() == 2 && (!best || s.length() > best->length())) best = &s;
	EXPECT_NE(best, nullptr);
	if (!best) return {};
	const auto a = best->points.front(), b = best->points.back();
	const double yaw = std::atan2(b[1] - a[1], b[0] - a[0]);
	return {a[0] + 8 * std::cos(yaw) + 1.8 * std::sin(yaw), a[1] + 8 * std::sin(yaw) - 1.8 * std::cos(yaw), 0, yaw, 0, 0};
}
}  // namespace placerec::test
