/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>

#include "verify/NearestInRows.h"

using namespace placerec;
using detail::NearestKernel;

namespace
{
/** A distance matrix of small integers: ties everywhere, the case where
 * "the first of equals" and "the second smallest value" must hold. */
detail::DistanceRows tiedDistances(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng)
{
	std::uniform_int_distribution<int> level(0, 5);
	DescriptorMatrix q(rows, 1), m(cols, 1);
	for (Eigen::Index i = 0; i < rows; i++) q(i, 0) = float(level(rng));
	for (Eigen::Index j = 0; j < cols; j++) m(j, 0) = float(level(rng));
	detail::DistanceRows d;
	detail::squaredDistances(q, m, d, NearestKernel::Portable);
	return d;
}

}  // namespace

// Every kernel against offering each value to NearestTwo in column order,
// and against the column scan written out: widths below, at and past one
// 16-lane vector, and a KITTI lidar frame's 1,200 points.
TEST(NearestInRows, EveryKernelGivesTheSequentialScansResults)
{
	std::mt19937_64 rng(5);
	for (const auto& [rows, cols] : {std::tuple{1, 1}, std::tuple{3, 2}, std::tuple{7, 15}, std::tuple{9, 16},
									 std::tuple{33, 17}, std::tuple{40, 47}, std::tuple{1200, 1200}})
	{
		SCOPED_TRACE(std::to_string(rows) + " x " + std::to_string(cols));
		const detail::DistanceRows d = tiedDistances(rows, cols, rng);
		for (const NearestKernel kernel : detail::availableKernels())
		{
			SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
			std::vector<NearestTwo> nearest;
			std::vector<Eigen::Index> best_row;
			detail::nearestTwoOfRows(d, nearest, kernel);
			detail::nearestRowOfColumns(d, best_row, kernel);
			ASSERT_EQ(nearest.size(), size_t(rows));
			ASSERT_EQ(best_row.size(), size_t(cols));
			for (Eigen::Index i = 0; i < rows; i++)
			{
				NearestTwo truth;
				for (Eigen::Index j = 0; j < cols; j++) truth.offer(d.row(i)[j], size_t(j));
				ASSERT_EQ(nearest[size_t(i)].best, truth.best) << "row " << i;
				ASSERT_EQ(nearest[size_t(i)].second, truth.second) << "row " << i;
				ASSERT_EQ(nearest[size_t(i)].arg, truth.arg) << "row " << i;
			}
			for (Eigen::Index j = 0; j < cols; j++)
			{
				Eigen::Index truth = 0;
				for (Eigen::Index i = 1; i < rows; i++)
					if (d.row(i)[j] < d.row(truth)[j]) truth = i;
				ASSERT_EQ(best_row[size_t(j)], truth) << "column " << j;
			}
		}
	}
}

TEST(NearestInRows, TheFirstOfEqualsIsTheNearestAndTheTieItsSecond)
{
	// Row 0: 4 at columns 3 and 19 (different lanes), 2 at column 20.
	DescriptorMatrix q(2, 1), m(24, 1);
	q << 0, 10;
	for (int j = 0; j < 24; j++) m(j, 0) = 3.f;
	m(3, 0) = m(19, 0) = 2.f;
	m(20, 0) = std::sqrt(2.f);
	for (const NearestKernel kernel : detail::availableKernels())
	{
		detail::DistanceRows d;
		detail::squaredDistances(q, m, d, NearestKernel::Portable);
		std::vector<NearestTwo> nearest;
		detail::nearestTwoOfRows(d, nearest, kernel);
		EXPECT_EQ(nearest[0].arg, 20u);
		EXPECT_EQ(nearest[0].second, d.row(0)[3]);
		// Row 1 is nearest to the 3s: the first of them, column 0.
		EXPECT_EQ(nearest[1].arg, 0u);
		EXPECT_EQ(nearest[1].best, nearest[1].second);
		std::vector<Eigen::Index> best_row;
		detail::nearestRowOfColumns(d, best_row, kernel);
		for (Eigen::Index j = 0; j < 24; j++) EXPECT_EQ(best_row[size_t(j)], 0);
	}
	// A matrix without columns or rows has no nearest.
	detail::DistanceRows empty;
	std::vector<NearestTwo> none;
	detail::nearestTwoOfRows(empty, none);
	EXPECT_TRUE(none.empty());
}
