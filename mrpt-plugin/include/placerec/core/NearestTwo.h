/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstddef>
#include <limits>

namespace placerec
{
/** The nearest and second-nearest of the candidates offered, by distance,
 * for a ratio test (Lowe's): `arg` is the nearest's index, meaningful once
 * `found()`. A candidate as near as the nearest so far becomes the second. */
struct NearestTwo
{
	float best = std::numeric_limits<float>::infinity();
	float second = std::numeric_limits<float>::infinity();
	size_t arg = 0;

	void offer(float distance, size_t index)
	{
		if (distance < best)
		{
			second = best;
			best = distance;
			arg = index;
		}
		else if (distance < second)
			second = distance;
	}
	bool found() const { return best < std::numeric_limits<float>::infinity(); }
};

}  // namespace placerec
