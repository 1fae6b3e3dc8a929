/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/features/VdLsdExtractor.h>
#include <placerec/io/KittiFiles.h>

#include <algorithm>
#include <random>
#include <unordered_map>

#include "TestData.h"
#include "core/CellIds.h"
#include "core/PointGrid.h"
#include "core/PointKdTree.h"

using namespace placerec;

namespace
{
/** A street-like cloud: ground, two facades and scattered clutter, around
 * an offset origin (negative coordinates, cells far from zero). */
std::vector<Eigen::Vector3f> streetCloud(uint64_t seed, size_t n = 20000)
{
	std::mt19937_64 rng(seed);
	std::uniform_real_distribution<float> u(0.f, 1.f);
	std::vector<Eigen::Vector3f> pts;
	const Eigen::Vector3f origin(-153.7f, 42.2f, -3.1f);
	for (size_t i = 0; i < n; i++)
	{
		const float a = u(rng), b = u(rng);
		switch (i % 4)
		{
			case 0: pts.push_back(origin + Eigen::Vector3f(40 * a, 20 * b, 0.01f * u(rng))); break;
			case 1: pts.push_back(origin + Eigen::Vector3f(40 * a, 0.f, 8 * b)); break;
			case 2: pts.push_back(origin + Eigen::Vector3f(40 * a, 20.f, 8 * b)); break;
			default: pts.push_back(origin + Eigen::Vector3f(40 * a, 20 * b, 3 * u(rng))); break;
		}
	}
	// Duplicates: the grid must return each copy.
	for (size_t i = 0; i < 50; i++) pts.push_back(pts[i * 7]);
	return pts;
}

/** The oracle: every point, the k-d tree's distance formula. */
std::vector<uint32_t> bruteForceWithin(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& q, float r)
{
	std::vector<uint32_t> out;
	for (size_t j = 0; j < pts.size(); j++)
	{
		const float dx = q.x() - pts[j].x(), dy = q.y() - pts[j].y(), dz = q.z() - pts[j].z();
		float d = 0;
		d += dx * dx;
		d += dy * dy;
		d += dz * dz;
		if (d < r * r) out.push_back(uint32_t(j));
	}
	return out;
}

struct Collect
{
	float radius_sq;
	std::vector<uint32_t>& out;
	void init() { out.clear(); }
	size_t size() const { return out.size(); }
	bool full() const { return true; }
	bool addPoint(float d2, size_t i)
	{
		if (d2 < radius_sq) out.push_back(uint32_t(i));
		return true;
	}
	float worstDist() const { return radius_sq; }
};

std::vector<uint32_t> sorted(std::vector<uint32_t> v)
{
	std::sort(v.begin(), v.end());
	return v;
}

/** The thinning as it was, by std::unordered_map: the oracle of voxelThin. */
std::vector<Eigen::Vector3f> voxelThinByMap(const std::vector<Eigen::Vector3f>& points, double voxel)
{
	struct Cell
	{
		Eigen::Vector3d sum = Eigen::Vector3d::Zero();
		uint32_t n = 0, order = 0;
	};
	std::unordered_map<uint64_t, Cell> cells;
	const double inv = 1.0 / voxel;
	for (const auto& p : points)
	{
		auto key = [&](float c) { return uint64_t(int64_t(std::floor(c * inv)) + (1 << 20)) & 0x1FFFFF; };
		const uint64_t k = key(p.x()) | key(p.y()) << 21 | key(p.z()) << 42;
		auto [it, fresh] = cells.try_emplace(k);
		if (fresh) it->second.order = uint32_t(cells.size() - 1);
		it->second.sum += p.cast<double>();
		it->second.n++;
	}
	std::vector<Eigen::Vector3f> out(cells.size());
	for (const auto& [k, c] : cells) out[c.order] = (c.sum / c.n).cast<float>();
	return out;
}
}  // namespace

TEST(CellIds, NumbersKeysInOrderOfFirstInsertionThroughGrowth)
{
	CellIds ids;
	std::vector<uint64_t> keys;
	for (int64_t i = 0; i < 5000; i++) keys.push_back(cellKey(i % 37 - 18, -i / 37, i * 3 % 11));
	for (size_t i = 0; i < keys.size(); i++) EXPECT_EQ(ids.insert(keys[i]), uint32_t(i));
	for (size_t i = 0; i < keys.size(); i++)
	{
		EXPECT_EQ(ids.insert(keys[i]), uint32_t(i));
		EXPECT_EQ(ids.find(keys[i]), uint32_t(i));
	}
	EXPECT_EQ(ids.size(), keys.size());
	EXPECT_EQ(ids.find(cellKey(1000, 1000, 1000)), CellIds::kNone);
	// Neighbouring coordinates, negative ones included, are distinct keys.
	EXPECT_NE(cellKey(-1, 0, 0), cellKey(0, 0, 0));
	EXPECT_NE(cellKey(0, -1, 0), cellKey(0, 0, -1));
}

TEST(PointGrid, FindsExactlyTheKdTreesNeighboursAtEveryRadius)
{
	const auto pts = streetCloud(7);
	const PointCloudView view{pts};
	PointKdTree tree(3, view, nanoflann::KDTreeSingleIndexAdaptorParams(32));
	tree.buildIndex();
	for (const double cell : {0.5, 1.0})
	{
		const PointGrid grid(pts, cell);
		for (const float r : {0.2f, 0.5f, 1.0f, 3.0f})
		{
			std::vector<uint32_t> by_grid, by_tree;
			size_t found = 0;
			for (size_t i = 0; i < pts.size(); i += 13)
			{
				grid.within(pts[i], r, by_grid);
				Collect c{r * r, by_tree};
				c.init();
				tree.radiusSearchCustomCallback(pts[i].data(), c, nanoflann::SearchParams(32, 0, false));
				ASSERT_EQ(sorted(by_grid), sorted(by_tree)) << "point " << i << ", r " << r << ", cell " << cell;
				found += by_grid.size();
			}
			EXPECT_GT(found, pts.size() / 13) << "r " << r;
			// Queries off the cloud too (the brute-force oracle).
			for (const Eigen::Vector3f q : {Eigen::Vector3f(-150.f, 50.f, -1.f), Eigen::Vector3f(-113.7f, 62.2f, 4.9f)})
			{
				grid.within(q, r, by_grid);
				EXPECT_EQ(sorted(by_grid), bruteForceWithin(pts, q, r));
			}
		}
	}
}

TEST(PointGrid, PointsExactlyARadiusApartAreNotNeighbours)
{
	// A lattice at the cell size itself: every neighbour distance lands on
	// a cell boundary, and r equal to the spacing excludes them (strict <).
	std::vector<Eigen::Vector3f> pts;
	for (int x = -3; x <= 3; x++)
		for (int y = -3; y <= 3; y++)
			for (int z = -3; z <= 3; z++) pts.emplace_back(0.5f * float(x), 0.5f * float(y), 0.5f * float(z));
	const PointGrid grid(pts, 0.5);
	std::vector<uint32_t> out;
	for (const float r : {0.5f, 0.50001f, 0.75f, 1.0f})
		for (size_t i = 0; i < pts.size(); i += 5)
		{
			grid.within(pts[i], r, out);
			EXPECT_EQ(sorted(out), bruteForceWithin(pts, pts[i], r)) << "r " << r;
		}
	grid.within(pts[171], 0.5f, out);
	EXPECT_EQ(out, std::vector<uint32_t>{171});
}

TEST(PointGrid, CellVisitsGiveEveryPointItsNeighboursOnce)
{
	const auto pts = streetCloud(11, 8000);
	const float r = 1.0f;
	const PointGrid grid(pts, double(r) * (1 + 1e-6));
	std::vector<int> visits(pts.size(), 0);
	std::vector<uint32_t> scratch, direct;
	for (size_t c = 0; c < grid.cells(); c++)
		grid.visitNeighboursOfCell(c, r, scratch, [&](uint32_t i, const std::vector<uint32_t>& around) {
			visits[i]++;
			grid.within(pts[i], r, direct);
			EXPECT_EQ(sorted(around), sorted(direct)) << "point " << i;
		});
	EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), long(pts.size()));
	// The same cloud gives the same order (the extractor's determinism).
	const PointGrid again(pts, double(r) * (1 + 1e-6));
	std::vector<uint32_t> a, b;
	grid.within(pts[100], 3.0f, a);
	again.within(pts[100], 3.0f, b);
	EXPECT_EQ(a, b);
}

TEST(PointGrid, RejectsACellVisitBeyondOneCellAndEmptyCloudsFindNothing)
{
	const auto pts = streetCloud(3, 400);
	const PointGrid grid(pts, 0.5);
	std::vector<uint32_t> scratch;
	EXPECT_THROW(grid.visitNeighboursOfCell(0, 0.6f, scratch, [](uint32_t, const std::vector<uint32_t>&) {}),
				 std::invalid_argument);
	EXPECT_THROW(PointGrid(pts, 0.0), std::invalid_argument);
	const std::vector<Eigen::Vector3f> none;
	const PointGrid empty(none, 1.0);
	EXPECT_EQ(empty.cells(), 0u);
	empty.within(Eigen::Vector3f::Zero(), 5.f, scratch);
	EXPECT_TRUE(scratch.empty());
}

TEST(PointGrid, VoxelThinIsTheMapBasedThinningBitForBit)
{
	const auto kitti = readKittiBin(test::dataPath("kitti00/velodyne/000094.bin")).points_sensor;
	for (const auto& cloud : {kitti, streetCloud(5)})
		for (const double voxel : {0.2, 0.3, 1.0})
		{
			const auto fast = voxelThin(cloud, voxel), oracle = voxelThinByMap(cloud, voxel);
			ASSERT_EQ(fast.size(), oracle.size()) << voxel;
			for (size_t i = 0; i < fast.size(); i++) ASSERT_EQ(fast[i], oracle[i]) << "voxel " << voxel << ", cell " << i;
			EXPECT_LT(fast.size(), cloud.size());
		}
	EXPECT_EQ(voxelThin(kitti, 0.0).size(), kitti.size());
}
