/* Multi-sensor place recognition (placerec). */
#pragma once
// The ratio test's and the mutual check's scans of a distance matrix
// (matchDescriptors): after the AVX distance tiles, the scalar scans with a
// branch per value were as slow as the products themselves.

#include <placerec/core/NearestTwo.h>

#include "DescriptorDistances.h"

#include <vector>

namespace placerec::detail
{
/** out[i]: the NearestTwo of row i's values offered in column order (the
 * nearest's column the first of equals, the second the second smallest
 * value). The AVX-512 scan keeps 16 column lanes and merges them, which
 * gives the same three numbers; the portable one offers every value (the
 * tests' oracle). */
void nearestTwoOfRows(const DistanceRows& d, std::vector<NearestTwo>& out, NearestKernel kernel = NearestKernel::Best);

/** out[j]: the row of column j's smallest value, the first of equals (-1
 * for a matrix without rows). */
void nearestRowOfColumns(
	const DistanceRows& d, std::vector<Eigen::Index>& out, NearestKernel kernel = NearestKernel::Best);

}  // namespace placerec::detail
