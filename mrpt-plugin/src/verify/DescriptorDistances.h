/* Multi-sensor place recognition (placerec). */
#pragma once
// All squared distances between two frames' descriptors: the largest cost
// of matching them (matchDescriptors' ratio test and mutual check scan the
// result). A lidar frame at KITTI size has about 1,200 salient points and
// two descriptors (64 and 243 values), compared with up to
// [loop_detection] max_hypotheses candidates a frame.

#include "../bow/NearestCentre.h"

#include <Eigen/Core>

#include <vector>

namespace placerec::detail
{
/** Row-major squared distances, d(i, j) = |q_i - m_j|^2 (at least 0): row i
 * at row(i), its first cols() values the match's descriptors in order. The
 * rows are padded (stride() >= cols()) for the AVX kernels' tiles. */
class DistanceRows
{
   public:
	Eigen::Index rows() const { return m_rows; }
	Eigen::Index cols() const { return m_cols; }
	size_t stride() const { return m_stride; }
	const float* row(Eigen::Index i) const { return m_values.data() + size_t(i) * m_stride; }
	float* row(Eigen::Index i) { return m_values.data() + size_t(i) * m_stride; }
	void resize(Eigen::Index rows, Eigen::Index cols, size_t stride, size_t padded_rows);

   private:
	Eigen::Index m_rows = 0, m_cols = 0;
	size_t m_stride = 0;
	std::vector<float, CacheLineAllocator<float>> m_values;
};

/** d(i, j) = |q_i - m_j|^2 for every row of q and of m. The AVX kernels
 * tile the product as nearestCentres() does, m packed as its centres, on
 * the calling thread (a stream's verification runs on its own); the
 * portable one is Eigen's product (the tests' oracle). The AVX kernels sum
 * in the same order and agree bit for bit; Eigen's product sums in
 * another, so a CPU without AVX2 may differ from them in the last bits
 * (and in a ratio test those bits decide). Throws std::invalid_argument
 * when a kernel asked for by name cannot run here. */
void squaredDistances(
	const DescriptorMatrix& q, const DescriptorMatrix& m, DistanceRows& out, NearestKernel kernel = NearestKernel::Best);

}  // namespace placerec::detail
