/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/RoadMap.h>

#include <algorithm>
#include <cmath>

namespace placerec::sim
{
RoadMap::RoadMap(const StreetNetwork& network, const std::array<double, 4>& bounds, double cell_m, double reach_m)
	: m_x0(bounds[0]), m_y0(bounds[1]), m_cell(cell_m), m_reach(reach_m)
{
	m_nx = int(std::ceil((bounds[2] - bounds[0]) / cell_m)) + 1;
	m_ny = int(std::ceil((bounds[3] - bounds[1]) / cell_m)) + 1;
	m_clearance.assign(size_t(m_nx) * size_t(m_ny), float(reach_m));
	for (const Street& s : network.streets)
		for (size_t k = 1; k < s.points.size(); k++)
		{
			const Point2 a = s.points[k - 1], b = s.points[k];
			const double half = s.width_m / 2, r = half + reach_m;
			const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
			const int i0 = std::max(0, int((std::min(a[0], b[0]) - r - m_x0) / cell_m));
			const int i1 = std::min(m_nx - 1, int((std::max(a[0], b[0]) + r - m_x0) / cell_m) + 1);
			const int j0 = std::max(0, int((std::min(a[1], b[1]) - r - m_y0) / cell_m));
			const int j1 = std::min(m_ny - 1, int((std::max(a[1], b[1]) + r - m_y0) / cell_m) + 1);
			for (int j = j0; j <= j1; j++)
				for (int i = i0; i <= i1; i++)
				{
					const double x = m_x0 + i * cell_m, y = m_y0 + j * cell_m;
					const double u = len2 > 0 ? std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / len2, 0.0, 1.0) : 0;
					const double d = std::hypot(x - a[0] - u * dx, y - a[1] - u * dy) - half;
					float& c = m_clearance[size_t(j) * size_t(m_nx) + size_t(i)];
					c = std::min(c, float(d));
				}
		}
}

double RoadMap::clearance(double x, double y) const
{
	// Bilinear between the four nearest samples.
	const double fx = (x - m_x0) / m_cell, fy = (y - m_y0) / m_cell;
	const int i = int(std::floor(fx)), j = int(std::floor(fy));
	if (i < 0 || j < 0 || i + 1 >= m_nx || j + 1 >= m_ny) return m_reach;
	const double u = fx - i, v = fy - j;
	auto at = [&](int a, int b) { return double(m_clearance[size_t(b) * size_t(m_nx) + size_t(a)]); };
	return (1 - v) * ((1 - u) * at(i, j) + u * at(i + 1, j)) + v * ((1 - u) * at(i, j + 1) + u * at(i + 1, j + 1));
}

}  // namespace placerec::sim
