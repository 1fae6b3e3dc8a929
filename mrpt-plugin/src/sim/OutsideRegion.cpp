/* Multi-sensor place recognition (placerec). */
#include "OutsideRegion.h"

#include <cmath>

namespace placerec::sim
{
OutsideRegion::OutsideRegion(const RoadMap& roads, const std::array<double, 4>& bounds, double cell_m)
	: m_x0(bounds[0]),
	  m_y0(bounds[1]),
	  m_cell(cell_m),
	  m_nx(int(std::ceil((bounds[2] - bounds[0]) / cell_m))),
	  m_ny(int(std::ceil((bounds[3] - bounds[1]) / cell_m))),
	  m_outside(size_t(m_nx) * size_t(m_ny), 0)
{
	// A flood fill from every edge cell off the roads, four-connected: a
	// carriageway (at least 6 m wide) is several cells across, so the fill
	// cannot leak through one diagonally.
	auto open = [&](int i, int j) {
		return !roads.onRoad(m_x0 + (i + 0.5) * m_cell, m_y0 + (j + 0.5) * m_cell);
	};
	std::vector<int> stack;
	auto push = [&](int i, int j) {
		if (i < 0 || j < 0 || i >= m_nx || j >= m_ny) return;
		uint8_t& cell = m_outside[size_t(j) * size_t(m_nx) + size_t(i)];
		if (cell || !open(i, j)) return;
		cell = 1;
		stack.push_back(j * m_nx + i);
	};
	for (int i = 0; i < m_nx; i++)
	{
		push(i, 0);
		push(i, m_ny - 1);
	}
	for (int j = 0; j < m_ny; j++)
	{
		push(0, j);
		push(m_nx - 1, j);
	}
	while (!stack.empty())
	{
		const int k = stack.back(), i = k % m_nx, j = k / m_nx;
		stack.pop_back();
		push(i + 1, j);
		push(i - 1, j);
		push(i, j + 1);
		push(i, j - 1);
	}
}

bool OutsideRegion::contains(double x, double y) const
{
	const int i = int(std::floor((x - m_x0) / m_cell)), j = int(std::floor((y - m_y0) / m_cell));
	if (i < 0 || j < 0 || i >= m_nx || j >= m_ny) return false;
	return m_outside[size_t(j) * size_t(m_nx) + size_t(i)] != 0;
}

}  // namespace placerec::sim
