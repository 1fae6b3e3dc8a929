/* Multi-sensor place recognition (placerec). */
#include <placerec/core/GroundClusters.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "CellIds.h"

namespace placerec
{
namespace
{
/** A cluster's extent along its main axis on the ground and across it. */
void measure(const std::vector<Eigen::Vector3f>& points, GroundCluster& c)
{
	double mx = 0, my = 0;
	c.top_m = -std::numeric_limits<float>::infinity();
	for (size_t i : c.members)
		mx += points[i].x(), my += points[i].y(), c.top_m = std::max(c.top_m, points[i].z());
	mx /= double(c.members.size()), my /= double(c.members.size());
	double cxx = 0, cxy = 0, cyy = 0;
	for (size_t i : c.members)
	{
		const double dx = points[i].x() - mx, dy = points[i].y() - my;
		cxx += dx * dx, cxy += dx * dy, cyy += dy * dy;
	}
	const double axis = 0.5 * std::atan2(2 * cxy, cxx - cyy), ux = std::cos(axis), uy = std::sin(axis);
	double lo_u = 0, hi_u = 0, lo_v = 0, hi_v = 0;
	for (size_t i : c.members)
	{
		const double dx = points[i].x() - mx, dy = points[i].y() - my;
		const double u = dx * ux + dy * uy, v = -dx * uy + dy * ux;
		lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u), lo_v = std::min(lo_v, v),
		hi_v = std::max(hi_v, v);
	}
	c.across_m = std::hypot(hi_u - lo_u, hi_v - lo_v);
}
}  // namespace

std::vector<GroundCluster> groundClusters(const std::vector<Eigen::Vector3f>& points, double cell_m)
{
	// Cells numbered in order of first appearance; each cell's points in
	// point order (a counting sort by cell).
	CellIds ids(points.size() / 2 + 1);
	std::vector<uint32_t> cell_of(points.size());
	std::vector<int64_t> ix, iy;
	const double inv = 1.0 / cell_m;
	for (size_t i = 0; i < points.size(); i++)
	{
		const int64_t x = int64_t(std::floor(points[i].x() * inv)),
		              y = int64_t(std::floor(points[i].y() * inv));
		const uint32_t c = ids.insert(cellKey(x, y, 0));
		if (c == ix.size()) ix.push_back(x), iy.push_back(y);
		cell_of[i] = c;
	}
	const size_t cells = ix.size();
	std::vector<uint32_t> first(cells + 1, 0), order(points.size());
	for (uint32_t c : cell_of) first[c + 1]++;
	for (size_t c = 0; c < cells; c++) first[c + 1] += first[c];
	{
		std::vector<uint32_t> next(first.begin(), first.end() - 1);
		for (size_t i = 0; i < points.size(); i++) order[next[cell_of[i]]++] = uint32_t(i);
	}

	std::vector<GroundCluster> clusters;
	std::vector<uint8_t> visited(cells, 0);
	std::vector<uint32_t> stack;
	for (uint32_t start = 0; start < cells; start++)
	{
		if (visited[start]) continue;
		GroundCluster cluster;
		visited[start] = 1;
		stack.assign(1, start);
		while (!stack.empty())
		{
			const uint32_t cell = stack.back();
			stack.pop_back();
			for (uint32_t k = first[cell]; k < first[cell + 1]; k++) cluster.members.push_back(order[k]);
			for (int64_t dx = -1; dx <= 1; dx++)
				for (int64_t dy = -1; dy <= 1; dy++)
				{
					if (!dx && !dy) continue;
					const uint32_t next = ids.find(cellKey(ix[cell] + dx, iy[cell] + dy, 0));
					if (next != CellIds::kNone && !visited[next])
					{
						visited[next] = 1;
						stack.push_back(next);
					}
				}
		}
		std::sort(cluster.members.begin(), cluster.members.end());
		measure(points, cluster);
		clusters.push_back(std::move(cluster));
	}
	return clusters;
}

}  // namespace placerec
