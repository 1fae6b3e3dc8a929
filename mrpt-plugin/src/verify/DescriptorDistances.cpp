/* Multi-sensor place recognition (placerec). */
// The distance matrix by the same register tiles as the nearest-centre
// search (bow/NearestCentre.cpp): the match's descriptors packed in panels
// of 16, dimension-major; a tile of query descriptors broadcast one value
// at a time against a panel's 16 (AVX2: 6 x 16, AVX-512: 12 x 32). The
// epilogue writes |q|^2 + |m|^2 - 2 q.m instead of folding an argmin in.
// Eigen's product, which the library is compiled for at SSE2, took two
// thirds of a lidar frame's verification with the 243-value descriptor.
#include "DescriptorDistances.h"

#include <immintrin.h>

#include <algorithm>
#include <stdexcept>

namespace placerec::detail
{
namespace
{
constexpr size_t kLanes = PackedCentres::kPanelWidth;  // match descriptors a panel
constexpr int kRowChunk = 192;	// query descriptors kept in cache while the panels pass

__attribute__((target("avx2,fma"))) void tileAvx2(
	const float* x, size_t x_stride, const float* query_norms, const float* panel, int d, const float* match_norms,
	float* out, size_t out_stride)
{
	constexpr int kRows = 6;
	__m256 acc0[kRows], acc1[kRows];
#pragma GCC unroll 6
	for (int r = 0; r < kRows; r++) acc0[r] = acc1[r] = _mm256_setzero_ps();
	for (int t = 0; t < d; t++)
	{
		const __m256 b0 = _mm256_load_ps(panel + size_t(t) * kLanes), b1 = _mm256_load_ps(panel + size_t(t) * kLanes + 8);
#pragma GCC unroll 6
		for (int r = 0; r < kRows; r++)
		{
			const __m256 a = _mm256_broadcast_ss(x + size_t(r) * x_stride + size_t(t));
			acc0[r] = _mm256_fmadd_ps(a, b0, acc0[r]);
			acc1[r] = _mm256_fmadd_ps(a, b1, acc1[r]);
		}
	}
	const __m256 minus2 = _mm256_set1_ps(-2.0f), zero = _mm256_setzero_ps();
	const __m256 n0 = _mm256_load_ps(match_norms), n1 = _mm256_load_ps(match_norms + 8);
#pragma GCC unroll 6
	for (int r = 0; r < kRows; r++)
	{
		const __m256 qn = _mm256_set1_ps(query_norms[r]);
		float* o = out + size_t(r) * out_stride;
		_mm256_store_ps(o, _mm256_max_ps(zero, _mm256_fmadd_ps(minus2, acc0[r], _mm256_add_ps(qn, n0))));
		_mm256_store_ps(o + 8, _mm256_max_ps(zero, _mm256_fmadd_ps(minus2, acc1[r], _mm256_add_ps(qn, n1))));
	}
}

__attribute__((target("avx512f"))) void tileAvx512(
	const float* x, size_t x_stride, const float* query_norms, const float* panel, int d, const float* match_norms,
	float* out, size_t out_stride)
{
	constexpr int kRows = 12;
	__m512 acc0[kRows], acc1[kRows];
#pragma GCC unroll 12
	for (int r = 0; r < kRows; r++) acc0[r] = acc1[r] = _mm512_setzero_ps();
	const float* second = panel + size_t(d) * kLanes;  // the next panel
	for (int t = 0; t < d; t++)
	{
		const __m512 b0 = _mm512_load_ps(panel + size_t(t) * kLanes), b1 = _mm512_load_ps(second + size_t(t) * kLanes);
#pragma GCC unroll 12
		for (int r = 0; r < kRows; r++)
		{
			const __m512 a = _mm512_set1_ps(x[size_t(r) * x_stride + size_t(t)]);
			acc0[r] = _mm512_fmadd_ps(a, b0, acc0[r]);
			acc1[r] = _mm512_fmadd_ps(a, b1, acc1[r]);
		}
	}
	const __m512 minus2 = _mm512_set1_ps(-2.0f), zero = _mm512_setzero_ps();
	const __m512 n0 = _mm512_load_ps(match_norms), n1 = _mm512_load_ps(match_norms + kLanes);
	// The zero-masked max of all lanes is the max: GCC 12's _mm512_max_ps
	// passes an undefined vector through and warns of it (-Wuninitialized).
	constexpr __mmask16 kAll = 0xFFFF;
#pragma GCC unroll 12
	for (int r = 0; r < kRows; r++)
	{
		const __m512 qn = _mm512_set1_ps(query_norms[r]);
		float* o = out + size_t(r) * out_stride;
		_mm512_store_ps(o, _mm512_maskz_max_ps(kAll, zero, _mm512_fmadd_ps(minus2, acc0[r], _mm512_add_ps(qn, n0))));
		_mm512_store_ps(o + kLanes, _mm512_maskz_max_ps(kAll, zero, _mm512_fmadd_ps(minus2, acc1[r], _mm512_add_ps(qn, n1))));
	}
}

using TileKernel = void (*)(const float*, size_t, const float*, const float*, int, const float*, float*, size_t);

/** Rows query descriptors a tile, Panels panels a tile (16 match
 * descriptors each). */
template <int Rows, size_t Panels>
void tiledDistances(const DescriptorMatrix& q, const DescriptorMatrix& m, DistanceRows& out, TileKernel tile)
{
	static_assert(kRowChunk % Rows == 0, "a chunk holds whole tiles");
	const PackedCentres packed = packCentres(m);  // padding: +inf norms, so +inf distances
	const int d = packed.d;
	const size_t panels = packed.norms.size() / kLanes;  // a multiple of 2 (packCentres)
	const Eigen::Index nq = q.rows();
	const size_t padded_rows = (size_t(nq) + Rows - 1) / Rows * Rows;
	out.resize(nq, m.rows(), panels * kLanes, padded_rows);
	std::vector<float> norms(padded_rows, 0.0f);
	for (Eigen::Index i = 0; i < nq; i++) norms[size_t(i)] = q.row(i).squaredNorm();
	// The last, partial tile's descriptors, zero-padded to Rows.
	std::vector<float> last(static_cast<size_t>(Rows) * static_cast<size_t>(d), 0.0f);
	const Eigen::Index full = nq / Rows * Rows;
	for (Eigen::Index i = full; i < nq; i++) std::copy_n(q.row(i).data(), d, last.data() + size_t(i - full) * size_t(d));
	for (Eigen::Index r0 = 0; r0 < nq; r0 += kRowChunk)
	{
		const Eigen::Index r1 = std::min<Eigen::Index>(nq, r0 + kRowChunk);
		for (size_t p = 0; p < panels; p += Panels)
			for (Eigen::Index r = r0; r < r1; r += Rows)
			{
				const bool partial = r + Rows > nq;
				const float* x = partial ? last.data() : q.row(r).data();
				tile(x, size_t(d), norms.data() + r, packed.panels.data() + p * size_t(d) * kLanes, d,
					 packed.norms.data() + p * kLanes, out.row(r) + p * kLanes, out.stride());
			}
	}
}

void portableDistances(const DescriptorMatrix& q, const DescriptorMatrix& m, DistanceRows& out)
{
	out.resize(q.rows(), m.rows(), size_t(m.rows()), size_t(q.rows()));
	if (m.rows() == 0) return;
	Eigen::Map<DescriptorMatrix, 0, Eigen::OuterStride<>> d(
		out.row(0), q.rows(), m.rows(), Eigen::OuterStride<>(Eigen::Index(out.stride())));
	d.noalias() = -2.0f * (q * m.transpose());
	d.colwise() += q.rowwise().squaredNorm();
	d.rowwise() += m.rowwise().squaredNorm().transpose();
	d = d.cwiseMax(0.0f);
}
}  // namespace

void DistanceRows::resize(Eigen::Index rows, Eigen::Index cols, size_t stride, size_t padded_rows)
{
	m_rows = rows;
	m_cols = cols;
	m_stride = stride;
	m_values.resize(std::max(size_t(rows), padded_rows) * stride);
}

void squaredDistances(const DescriptorMatrix& q, const DescriptorMatrix& m, DistanceRows& out, NearestKernel kernel)
{
	if (q.cols() != m.cols() && q.rows() > 0 && m.rows() > 0)
		throw std::invalid_argument("squaredDistances: descriptors of different lengths");
	if (kernel == NearestKernel::Best) kernel = fastestKernel();
	if (!kernelAvailable(kernel)) throw std::invalid_argument("squaredDistances: that kernel does not run on this CPU");
	if (kernel == NearestKernel::Portable || q.rows() == 0 || m.rows() == 0)
		portableDistances(q, m, out);
	else if (kernel == NearestKernel::Avx512)
		tiledDistances<12, 2>(q, m, out, tileAvx512);
	else
		tiledDistances<6, 1>(q, m, out, tileAvx2);
}

}  // namespace placerec::detail
