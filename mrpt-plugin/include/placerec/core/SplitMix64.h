/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>

namespace placerec
{
/** SplitMix64 (Steele, Lea, Flood): a tiny generator whose output depends on
 * nothing but its seed, on every platform and standard library; the
 * project's reproducible randomness (RANSAC sampling, the simulator) is
 * built on it. */
struct SplitMix64
{
	uint64_t state = 0;

	uint64_t next()
	{
		uint64_t z = (state += 0x9E3779B97F4A7C15ull);
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
		return z ^ (z >> 31);
	}
	/** Uniform in [0, n). */
	uint64_t below(uint64_t n) { return next() % n; }
};

}  // namespace placerec
