/* Multi-sensor place recognition (placerec). */
#include "PointGrid.h"

#include <algorithm>
#include <stdexcept>

namespace placerec
{
PointGrid::PointGrid(const std::vector<Eigen::Vector3f>& points, double cell_size_m)
	: m_inv_size(1.0 / cell_size_m), m_ids(points.size() / 4)
{
	if (!(cell_size_m > 0)) throw std::invalid_argument("PointGrid: the cell size must be positive");
	// A counting sort by cell: ids in order of each cell's first point, a
	// cell's points in index order, so the layout depends on the cloud alone.
	std::vector<uint32_t> cell_of(points.size());
	std::vector<uint32_t> count;
	for (size_t i = 0; i < points.size(); i++)
	{
		const uint32_t c = m_ids.insert(cellKeyOf(points[i].x(), points[i].y(), points[i].z(), m_inv_size));
		if (c == count.size()) count.push_back(0);
		count[c]++;
		cell_of[i] = c;
	}
	m_begin.assign(count.size() + 1, 0);
	for (size_t c = 0; c < count.size(); c++) m_begin[c + 1] = m_begin[c] + count[c];
	std::vector<uint32_t> next(m_begin.begin(), m_begin.end() - 1);
	m_index.resize(points.size());
	m_x.resize(points.size());
	m_y.resize(points.size());
	m_z.resize(points.size());
	for (size_t i = 0; i < points.size(); i++)
	{
		const uint32_t k = next[cell_of[i]]++;
		m_index[k] = uint32_t(i);
		m_x[k] = points[i].x();
		m_y[k] = points[i].y();
		m_z[k] = points[i].z();
	}
}

void PointGrid::within(const Eigen::Vector3f& q, float radius_m, std::vector<uint32_t>& out) const
{
	out.clear();
	if (m_index.empty()) return;
	// Every cell a point within r can be in: a float within r of q.x lies
	// in (q.x - r, q.x + r), exact in double.
	auto lo = [&](float v) { return cellCoordinate(double(v) - double(radius_m), m_inv_size); };
	auto hi = [&](float v) { return cellCoordinate(double(v) + double(radius_m), m_inv_size); };
	const int64_t x0 = lo(q.x()), x1 = hi(q.x()), y0 = lo(q.y()), y1 = hi(q.y()), z0 = lo(q.z()), z1 = hi(q.z());
	const double size = cellSize(), r2 = double(radius_m) * double(radius_m);
	// The squared gap along one axis between q and the cells at coordinate c
	// (zero for q's own): cells farther than r in all are skipped.
	auto gap2 = [&](float v, int64_t c) {
		const double below = double(c) * size - double(v), above = double(v) - double(c + 1) * size;
		const double g = std::max(0.0, std::max(below, above));
		return g * g;
	};
	for (int64_t cx = x0; cx <= x1; cx++)
	{
		const double gx = gap2(q.x(), cx);
		for (int64_t cy = y0; cy <= y1; cy++)
		{
			const double gxy = gx + gap2(q.y(), cy);
			if (gxy >= r2) continue;
			for (int64_t cz = z0; cz <= z1; cz++)
			{
				// A cell is skipped only when clearly out of reach, so that
				// the rounding of the gap never drops a neighbour.
				if (gxy + gap2(q.z(), cz) >= r2 * (1 + 1e-6) + 1e-12) continue;
				const uint32_t c = m_ids.find(cellKey(cx, cy, cz));
				if (c == CellIds::kNone) continue;
				appendWithin(q.x(), q.y(), q.z(), radius_m, {m_begin[c], m_begin[c + 1]}, out);
			}
		}
	}
}

size_t PointGrid::neighbourRanges(size_t c, float radius_m, std::pair<uint32_t, uint32_t> out[27]) const
{
	if (double(radius_m) > cellSize())
		throw std::invalid_argument("PointGrid: a cell's neighbours reach one cell, the radius exceeds it");
	// The cell's coordinates, from any of its points.
	const uint32_t first = m_begin[c];
	const int64_t cx = cellCoordinate(m_x[first], m_inv_size), cy = cellCoordinate(m_y[first], m_inv_size),
				  cz = cellCoordinate(m_z[first], m_inv_size);
	size_t n = 0;
	for (int64_t dx = -1; dx <= 1; dx++)
		for (int64_t dy = -1; dy <= 1; dy++)
			for (int64_t dz = -1; dz <= 1; dz++)
			{
				const uint32_t k = m_ids.find(cellKey(cx + dx, cy + dy, cz + dz));
				if (k != CellIds::kNone) out[n++] = {m_begin[k], m_begin[k + 1]};
			}
	return n;
}

}  // namespace placerec
