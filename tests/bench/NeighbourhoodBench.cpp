/* Multi-sensor place recognition (placerec). */
// Why VD-LSD finds neighbourhoods in a k-d tree even for organised
// (ring/azimuth) scans: the same radius searches on the voxel-thinned KITTI
// scan, one core, by the library's k-d tree and by a sensor-centred angular
// grid (elevation rings x azimuth columns, the structure of a rotating
// scan). A ball of radius r at range rho spans asin(r / rho) in every
// direction, so the grid must visit a window of cells that is wide near the
// sensor; it finds the same neighbours (checked) but visits several times
// as many candidates. A grid of cubic cells (core/PointGrid, VD-LSD's
// since 2026-12-24) finds exactly the k-d tree's neighbours faster: its
// cells are the ball's own scale wherever the point is.
#include <benchmark/benchmark.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/io/KittiFiles.h>

#include <cmath>

#include "TestData.h"
#include "core/PointGrid.h"
#include "core/PointKdTree.h"

using namespace placerec;

namespace
{
const std::vector<Eigen::Vector3f>& thinnedKittiScan()
{
	static const auto pts =
		voxelThin(readKittiBin(test::dataPath("kitti00/velodyne/000094.bin")).points_sensor, VdLsdOptions{}.voxel_size_m);
	return pts;
}

struct CountWithin
{
	float radius_sq;
	size_t found = 0;
	void init() {}
	size_t size() const { return 0; }
	bool full() const { return true; }
	bool addPoint(float d2, size_t)
	{
		found += d2 < radius_sq;
		return true;
	}
	float worstDist() const { return radius_sq; }
};

/** Points bucketed by direction from the sensor in cells of `cell` rad. */
class AngularGrid
{
   public:
	AngularGrid(const std::vector<Eigen::Vector3f>& pts, double cell)
		: m_cell(cell), m_rows(int(std::ceil(M_PI / cell))), m_cols(int(std::ceil(2 * M_PI / cell)))
	{
		std::vector<int> cell_of(pts.size());
		m_start.assign(size_t(m_rows) * size_t(m_cols) + 1, 0);
		for (size_t i = 0; i < pts.size(); i++)
		{
			cell_of[i] = cellOf(pts[i]);
			m_start[size_t(cell_of[i]) + 1]++;
		}
		for (size_t c = 1; c < m_start.size(); c++) m_start[c] += m_start[c - 1];
		m_sorted.resize(pts.size());
		std::vector<uint32_t> next(m_start.begin(), m_start.end() - 1);
		for (size_t i = 0; i < pts.size(); i++) m_sorted[next[size_t(cell_of[i])]++] = pts[i];
	}

	/** Neighbours of p within r; `visited` counts the candidates. */
	size_t countWithin(const Eigen::Vector3f& p, float r, size_t& visited) const
	{
		const double rho = p.norm(), el = elevation(p), az = std::atan2(p.y(), p.x());
		int r0 = 0, r1 = m_rows - 1, half = m_cols;
		if (rho > r)
		{
			const double alpha = std::asin(r / rho), lo = el - alpha, hi = el + alpha;
			r0 = std::max(0, row(lo) - 1);
			r1 = std::min(m_rows - 1, row(hi) + 1);
			// Azimuth apart at most 2 asin(sin(alpha / 2) / cos e), e the
			// band's largest |elevation|.
			const double c = std::cos(std::min(M_PI / 2, std::max(std::abs(lo), std::abs(hi))));
			const double s = c > 0 ? std::sin(alpha / 2) / c : 2.0;
			if (s < 1) half = int(std::ceil(2 * std::asin(s) / m_cell)) + 1;
		}
		const int a0 = col(az);
		size_t found = 0;
		auto scan = [&](int cell) {
			for (uint32_t k = m_start[size_t(cell)]; k < m_start[size_t(cell) + 1]; k++)
			{
				visited++;
				found += (m_sorted[k] - p).squaredNorm() < r * r;
			}
		};
		for (int e = r0; e <= r1; e++)
		{
			if (2 * half + 1 >= m_cols)
				for (int a = 0; a < m_cols; a++) scan(e * m_cols + a);
			else
				for (int d = -half; d <= half; d++) scan(e * m_cols + (a0 + d + m_cols) % m_cols);
		}
		return found;
	}

   private:
	static double elevation(const Eigen::Vector3f& p) { return std::atan2(p.z(), std::hypot(p.x(), p.y())); }
	int row(double el) const { return std::clamp(int((el + M_PI / 2) / m_cell), 0, m_rows - 1); }
	int col(double az) const { return std::clamp(int((az + M_PI) / m_cell), 0, m_cols - 1); }
	int cellOf(const Eigen::Vector3f& p) const
	{
		return row(elevation(p)) * m_cols + col(std::atan2(p.y(), p.x()));
	}

	double m_cell;
	int m_rows, m_cols;
	std::vector<uint32_t> m_start;
	std::vector<Eigen::Vector3f> m_sorted;
};

size_t kdTreeCount(const std::vector<Eigen::Vector3f>& pts, float r)
{
	const PointCloudView view{pts};
	PointKdTree tree(3, view, nanoflann::KDTreeSingleIndexAdaptorParams(32));
	tree.buildIndex();
	size_t found = 0;
	for (const auto& p : pts)
	{
		CountWithin c{r * r};
		tree.radiusSearchCustomCallback(p.data(), c, nanoflann::SearchParams(32, 0, false));
		found += c.found;
	}
	return found;
}
}  // namespace

// Arg: radius in decimetres (VD-LSD's shape radius 1 m, support 3 m).
static void BM_NeighbourhoodsKdTree(benchmark::State& state)
{
	const auto& pts = thinnedKittiScan();
	const float r = float(state.range(0)) / 10;
	size_t found = 0;
	for (auto _ : state) found = kdTreeCount(pts, r);
	state.counters["points"] = double(pts.size());
	state.counters["neighbours"] = double(found);
}
BENCHMARK(BM_NeighbourhoodsKdTree)->ArgName("radius_dm")->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

// Args: radius in decimetres, cell size in tenths of a degree.
static void BM_NeighbourhoodsAngularGrid(benchmark::State& state)
{
	const auto& pts = thinnedKittiScan();
	const float r = float(state.range(0)) / 10;
	const double cell = double(state.range(1)) / 10 * M_PI / 180;
	size_t found = 0, visited = 0;
	for (auto _ : state)
	{
		const AngularGrid grid(pts, cell);
		found = visited = 0;
		for (const auto& p : pts) found += grid.countWithin(p, r, visited);
	}
	// The same pairs, up to the rounding of distances at the radius itself
	// (the two compute |a - b|^2 in different orders).
	const size_t by_tree = kdTreeCount(pts, r);
	if (std::abs(double(found) - double(by_tree)) > 1e-6 * double(by_tree))
		state.SkipWithError("the angular grid missed neighbours the k-d tree found");
	state.counters["neighbours"] = double(found);
	state.counters["kd_tree_neighbours"] = double(by_tree);
	state.counters["candidates"] = double(visited);
}
BENCHMARK(BM_NeighbourhoodsAngularGrid)
	->ArgNames({"radius_dm", "cell_ddeg"})
	->Args({10, 5})
	->Args({10, 10})
	->Args({10, 20})
	->Args({30, 10})
	->Args({30, 20})
	->Unit(benchmark::kMillisecond);

// Args: radius in decimetres, cell size in decimetres. Every point's
// neighbours as VD-LSD finds them: by cell (visitNeighboursOfCell, the
// shape pass) where the radius fits a cell, else point by point (within).
static void BM_NeighbourhoodsCellGrid(benchmark::State& state)
{
	const auto& pts = thinnedKittiScan();
	const float r = float(state.range(0)) / 10;
	const double cell = double(state.range(1)) / 10 * (1 + 1e-6);
	size_t found = 0;
	std::vector<uint32_t> scratch;
	for (auto _ : state)
	{
		const PointGrid grid(pts, cell);
		found = 0;
		if (double(r) <= cell)
			for (size_t c = 0; c < grid.cells(); c++)
				grid.visitNeighboursOfCell(
					c, r, scratch, [&](uint32_t, const std::vector<uint32_t>& around) { found += around.size(); });
		else
			for (const auto& p : pts)
			{
				grid.within(p, r, scratch);
				found += scratch.size();
			}
	}
	const size_t by_tree = kdTreeCount(pts, r);
	if (found != by_tree) state.SkipWithError("the cell grid found other neighbours than the k-d tree");
	state.counters["neighbours"] = double(found);
	state.counters["kd_tree_neighbours"] = double(by_tree);
}
BENCHMARK(BM_NeighbourhoodsCellGrid)
	->ArgNames({"radius_dm", "cell_dm"})
	->Args({10, 10})
	->Args({30, 10})
	->Args({30, 30})
	->Unit(benchmark::kMillisecond);
