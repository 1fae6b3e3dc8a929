/* Multi-sensor place recognition (placerec). */
#pragma once
// Private to the library: fixed-radius neighbours by a grid of cubic cells.

#include "CellIds.h"

#include <Eigen/Core>

#include <cstdint>
#include <utility>
#include <vector>

namespace placerec
{
/** The points of a cloud bucketed in cubic cells, for VD-LSD's radius
 * searches (every point's shape neighbours, then the salient points'
 * suppression and support neighbours). It finds exactly the k-d tree's
 * neighbours, the points p with |q - p|^2 < r^2 summed in float over x,
 * y, z as nanoflann sums them, in another (deterministic) order: cell by
 * cell, by index within a cell. On the thinned KITTI scan, every point's
 * neighbours at the shape radius (1 m cells, cell by cell) took 19.8 ms
 * against the k-d tree's 30.0, build included; at three cells' radius
 * point by point 113 ms against 71.6, which VD-LSD pays for its 1,500
 * salient points only (tests/bench/NeighbourhoodBench.cpp). */
class PointGrid
{
   public:
	/** The grid copies the coordinates (cell by cell). */
	PointGrid(const std::vector<Eigen::Vector3f>& points, double cell_size_m);

	/** The indices of the points within `radius_m` of q (q itself among
	 * them when it is a point of the cloud), into `out` (cleared first). */
	void within(const Eigen::Vector3f& q, float radius_m, std::vector<uint32_t>& out) const;

	/** The cells, for a pass over every point's neighbours. */
	size_t cells() const { return m_begin.empty() ? 0 : m_begin.size() - 1; }

	/** For each point of cell c, in cell order, `visit(i, neighbours)` with
	 * the indices of the points within `radius_m` of point i: the
	 * neighbouring cells are looked up once for the whole cell. The radius
	 * must not exceed the cell size (std::invalid_argument otherwise);
	 * `scratch` holds the neighbours between calls. */
	template <class Visit>
	void visitNeighboursOfCell(size_t c, float radius_m, std::vector<uint32_t>& scratch, Visit&& visit) const
	{
		std::pair<uint32_t, uint32_t> ranges[27];
		const size_t n = neighbourRanges(c, radius_m, ranges);
		for (uint32_t k = m_begin[c]; k < m_begin[c + 1]; k++)
		{
			scratch.clear();
			for (size_t r = 0; r < n; r++) appendWithin(m_x[k], m_y[k], m_z[k], radius_m, ranges[r], scratch);
			visit(m_index[k], static_cast<const std::vector<uint32_t>&>(scratch));
		}
	}

	double cellSize() const { return 1.0 / m_inv_size; }

   private:
	/** The point ranges of cell c and of its 26 neighbours that exist;
	 * throws unless radius_m <= the cell size. */
	size_t neighbourRanges(size_t c, float radius_m, std::pair<uint32_t, uint32_t> out[27]) const;

	/** Appends the points of `range` within r of (x, y, z). The distance is
	 * nanoflann's L2_Simple_Adaptor's to the bit: ((0 + dx^2) + dy^2) + dz^2
	 * of the query minus the point, and the same strict test. */
	void appendWithin(
		float x, float y, float z, float r, std::pair<uint32_t, uint32_t> range, std::vector<uint32_t>& out) const
	{
		// Locals, not members: out's growth could alias them for the compiler.
		const float r2 = r * r;
		const float *xs = m_x.data(), *ys = m_y.data(), *zs = m_z.data();
		const uint32_t* index = m_index.data();
		for (uint32_t j = range.first; j < range.second; j++)
		{
			const float dx = x - xs[j], dy = y - ys[j], dz = z - zs[j];
			float d = 0;
			d += dx * dx;
			d += dy * dy;
			d += dz * dz;
			if (d < r2) out.push_back(index[j]);
		}
	}

	double m_inv_size;
	CellIds m_ids;
	/** Cell c's points are m_index[m_begin[c] .. m_begin[c + 1]), their
	 * coordinates copied alongside (a cell's scan reads contiguous memory). */
	std::vector<uint32_t> m_begin, m_index;
	std::vector<float> m_x, m_y, m_z;
};

}  // namespace placerec
