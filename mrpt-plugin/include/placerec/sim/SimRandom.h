/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/SplitMix64.h>

#include <cmath>
#include <cstdint>
#include <string_view>

namespace placerec::sim
{
/** The simulator's random numbers. Own generator and distributions
 * (SplitMix64, Box-Muller) rather than <random>'s, whose distributions differ
 * between standard libraries: a seed must give the same drive everywhere.
 *
 * Each consumer draws from its own stream, derived from the seed and a
 * purpose ("world", "lidar-noise", frame index...), so changing how many
 * numbers one part draws never changes another part's output. */
class SimRandom
{
   public:
	explicit SimRandom(uint64_t seed) : m_gen{seed} {}

	/** A stream for one purpose, independent of the others of the seed. */
	static SimRandom stream(uint64_t seed, std::string_view purpose, uint64_t index = 0)
	{
		uint64_t h = 1469598103934665603ull;  // FNV-1a of the purpose
		for (char c : purpose) h = (h ^ uint8_t(c)) * 1099511628211ull;
		SimRandom mix(seed ^ h);
		mix.next();
		SimRandom r(mix.next() ^ (index * 0x9E3779B97F4A7C15ull));
		r.next();
		return r;
	}

	uint64_t next() { return m_gen.next(); }
	/** Uniform in [0, 1). */
	double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }
	double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
	/** Uniform integer in [lo, hi]. */
	int integer(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }
	bool chance(double p) { return uniform() < p; }
	double normal(double mean = 0, double sigma = 1)
	{
		if (m_has_spare)
		{
			m_has_spare = false;
			return mean + sigma * m_spare;
		}
		double u = 0;
		while (u <= 0) u = uniform();
		const double v = uniform();
		const double r = std::sqrt(-2.0 * std::log(u));
		m_spare = r * std::sin(2 * M_PI * v);
		m_has_spare = true;
		return mean + sigma * r * std::cos(2 * M_PI * v);
	}

   private:
	SplitMix64 m_gen;
	double m_spare = 0;
	bool m_has_spare = false;
};

}  // namespace placerec::sim
