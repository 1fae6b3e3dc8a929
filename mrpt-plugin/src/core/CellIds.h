/* Multi-sensor place recognition (placerec). */
#pragma once
// Private to the library: dense ids for the cubic cells of a point cloud.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace placerec
{
/** A cell's 64-bit key from its integer coordinates, 21 bits each (cells
 * +-2^20 from the origin: +-10 km at 1 cm cells). */
inline uint64_t cellKey(int64_t x, int64_t y, int64_t z)
{
	auto field = [](int64_t c) { return uint64_t(c + (int64_t(1) << 20)) & 0x1FFFFF; };
	return field(x) | field(y) << 21 | field(z) << 42;
}

/** The integer coordinate of the cell holding `v`, cells of 1 / inv_size:
 * in double, so that v - r and v + r of a float v bracket every float
 * within r of it (floor of a rounded product is monotone in v). */
inline int64_t cellCoordinate(double v, double inv_size) { return int64_t(std::floor(v * inv_size)); }

/** The key of the cell holding point (x, y, z). */
inline uint64_t cellKeyOf(float x, float y, float z, double inv_size)
{
	return cellKey(cellCoordinate(x, inv_size), cellCoordinate(y, inv_size), cellCoordinate(z, inv_size));
}

/** Dense ids 0, 1, 2, ... for cell keys in the order they are first
 * inserted, by open addressing in two flat arrays: the voxel thinning and
 * the point grid look a cell up for every point of a 360,000-point local
 * map, where std::unordered_map's node per cell cost most of the thinning. */
class CellIds
{
   public:
	static constexpr uint32_t kNone = ~0u;

	explicit CellIds(size_t expected = 0) { reserveSlots(expected); }

	/** The id of `key`: size() before the call when it is new. */
	uint32_t insert(uint64_t key)
	{
		if (2 * (m_size + 1) > m_keys.size()) grow();
		for (size_t s = slot(key);; s = (s + 1) & m_mask)
		{
			if (m_keys[s] == key) return m_ids[s];
			if (m_keys[s] == kEmpty)
			{
				m_keys[s] = key;
				m_ids[s] = uint32_t(m_size);
				return uint32_t(m_size++);
			}
		}
	}

	/** The id of `key`, kNone if it was never inserted. */
	uint32_t find(uint64_t key) const
	{
		for (size_t s = slot(key);; s = (s + 1) & m_mask)
		{
			if (m_keys[s] == key) return m_ids[s];
			if (m_keys[s] == kEmpty) return kNone;
		}
	}

	size_t size() const { return m_size; }

   private:
	/** No cell has it: cellKey() leaves the top bit clear. */
	static constexpr uint64_t kEmpty = ~uint64_t(0);

	size_t slot(uint64_t key) const { return size_t((key * 0x9E3779B97F4A7C15ull) >> 24) & m_mask; }

	void reserveSlots(size_t expected)
	{
		size_t capacity = 16;
		while (capacity < 2 * expected) capacity *= 2;
		m_keys.assign(capacity, kEmpty);
		m_ids.assign(capacity, 0);
		m_mask = capacity - 1;
	}

	void grow()
	{
		std::vector<uint64_t> keys;
		std::vector<uint32_t> ids;
		keys.swap(m_keys);
		ids.swap(m_ids);
		reserveSlots(keys.size());
		for (size_t i = 0; i < keys.size(); i++)
		{
			if (keys[i] == kEmpty) continue;
			size_t s = slot(keys[i]);
			while (m_keys[s] != kEmpty) s = (s + 1) & m_mask;
			m_keys[s] = keys[i];
			m_ids[s] = ids[i];
		}
	}

	std::vector<uint64_t> m_keys;
	std::vector<uint32_t> m_ids;
	size_t m_mask = 0, m_size = 0;
};

}  // namespace placerec
