/* Multi-sensor place recognition (placerec). */
#include <placerec/verify/FreeSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace placerec
{
namespace
{
constexpr double kMaxElevationRad = 60.0 * M_PI / 180.0;
}

RayEnds::RayEnds(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin, double cell_deg)
	: m_origin(origin), m_cell_rad(cell_deg * M_PI / 180.0)
{
	m_cols = std::max(1, int(std::ceil(2 * M_PI / m_cell_rad)));
	m_rows = std::max(1, int(std::ceil(2 * kMaxElevationRad / m_cell_rad)));
	m_nearest.assign(size_t(m_rows) * size_t(m_cols), std::numeric_limits<float>::infinity());
	for (const auto& p : points)
	{
		int row, col;
		float range;
		if (!cellOf(p, row, col, range)) continue;
		float& cell = m_nearest[size_t(row) * size_t(m_cols) + size_t(col)];
		cell = std::min(cell, range);
	}
}

bool RayEnds::cellOf(const Eigen::Vector3f& p, int& row, int& col, float& range) const
{
	const Eigen::Vector3f d = p - m_origin;
	range = d.norm();
	if (range < 1e-3f) return false;
	const double elevation = std::asin(d.z() / range);
	if (std::abs(elevation) >= kMaxElevationRad) return false;
	row = std::clamp(int((elevation + kMaxElevationRad) / m_cell_rad), 0, m_rows - 1);
	col = int((std::atan2(d.y(), d.x()) + M_PI) / m_cell_rad) % m_cols;
	return true;
}

float RayEnds::nearestReturnAround(const Eigen::Vector3f& p) const
{
	int row, col;
	float range;
	if (!cellOf(p, row, col, range)) return -1;
	float nearest = std::numeric_limits<float>::infinity();
	for (int dr = -1; dr <= 1; dr++)
	{
		const int r = row + dr;
		if (r < 0 || r >= m_rows) continue;
		for (int dc = -1; dc <= 1; dc++)
		{
			const int c = (col + dc + m_cols) % m_cols;
			nearest = std::min(nearest, m_nearest[size_t(r) * size_t(m_cols) + size_t(c)]);
		}
	}
	return std::isfinite(nearest) ? nearest : -1;
}

namespace
{
/** Splits conflicting points into clusters of ground cells (8-connected,
 * `cell_m` square) and sorts each cluster's points into `movable` when it
 * fits MovableSize, into `conflicts` otherwise. */
void sortConflicts(const std::vector<Eigen::Vector3f>& points, const MovableSize& size, FreeSpaceConflicts& out)
{
	std::unordered_map<int64_t, std::vector<size_t>> cells;
	auto key = [](int64_t ix, int64_t iy) { return (ix << 32) ^ (iy & 0xffffffff); };
	for (size_t i = 0; i < points.size(); i++)
		cells[key(int64_t(std::floor(points[i].x() / size.cell_m)), int64_t(std::floor(points[i].y() / size.cell_m)))]
			.push_back(i);
	std::unordered_map<int64_t, bool> visited;
	for (const auto& [start, unused] : cells)
	{
		if (visited[start]) continue;
		// Flood fill over occupied neighbouring cells.
		std::vector<size_t> members;
		std::vector<int64_t> stack{start};
		visited[start] = true;
		while (!stack.empty())
		{
			const int64_t cell = stack.back();
			stack.pop_back();
			const auto& here = cells.at(cell);
			members.insert(members.end(), here.begin(), here.end());
			const int64_t ix = cell >> 32, iy = int32_t(cell & 0xffffffff);
			for (int64_t dx = -1; dx <= 1; dx++)
				for (int64_t dy = -1; dy <= 1; dy++)
				{
					const int64_t next = key(ix + dx, iy + dy);
					if ((dx || dy) && cells.count(next) && !visited[next])
					{
						visited[next] = true;
						stack.push_back(next);
					}
				}
		}
		// Its extent along its own main axis and across it (a car parked
		// at any angle to the vehicle measures its length and width).
		double mx = 0, my = 0;
		float top = -std::numeric_limits<float>::infinity();
		for (size_t i : members) mx += points[i].x(), my += points[i].y(), top = std::max(top, points[i].z());
		mx /= double(members.size()), my /= double(members.size());
		double cxx = 0, cxy = 0, cyy = 0;
		for (size_t i : members)
		{
			const double dx = points[i].x() - mx, dy = points[i].y() - my;
			cxx += dx * dx, cxy += dx * dy, cyy += dy * dy;
		}
		const double axis = 0.5 * std::atan2(2 * cxy, cxx - cyy), ux = std::cos(axis), uy = std::sin(axis);
		double lo_u = 0, hi_u = 0, lo_v = 0, hi_v = 0;
		for (size_t i : members)
		{
			const double dx = points[i].x() - mx, dy = points[i].y() - my;
			const double u = dx * ux + dy * uy, v = -dx * uy + dy * ux;
			lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u), lo_v = std::min(lo_v, v), hi_v = std::max(hi_v, v);
		}
		const size_t count = members.size();
		const double across = std::hypot(hi_u - lo_u, hi_v - lo_v);
		(across <= size.length_m && top <= size.height_m ? out.movable : out.conflicts) += count;
	}
}
}  // namespace

FreeSpaceConflicts freeSpaceConflicts(
	const RayEnds& match, const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& T,
	double structure_height_m, double margin_m, double margin_per_m, const MovableSize& movable)
{
	FreeSpaceConflicts out;
	const Eigen::Isometry3f Tf = T.cast<float>();
	std::vector<Eigen::Vector3f> conflicting;
	for (const auto& q : query)
	{
		if (q.z() <= structure_height_m) continue;
		const Eigen::Vector3f p = Tf * q;
		const float nearest = match.nearestReturnAround(p);
		if (nearest < 0) continue;
		out.checked++;
		const double range = (p - match.origin()).norm();
		if (nearest > range + margin_m + margin_per_m * range) conflicting.push_back(q);
	}
	if (movable.length_m > 0)
		sortConflicts(conflicting, movable, out);
	else
		out.conflicts = conflicting.size();
	return out;
}

}  // namespace placerec
