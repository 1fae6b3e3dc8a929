/* Multi-sensor place recognition (placerec). */
#include <placerec/verify/FreeSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
	if (!movable.enabled())
		out.conflicts = conflicting.size();
	else
		for (const GroundCluster& c : groundClusters(conflicting, movable.cell_m))
			(movable.fits(c) ? out.movable : out.conflicts) += c.members.size();
	return out;
}

}  // namespace placerec
