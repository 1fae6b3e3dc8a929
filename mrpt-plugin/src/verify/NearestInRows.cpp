/* Multi-sensor place recognition (placerec). */
#include "NearestInRows.h"

#include <immintrin.h>

#include <limits>
#include <stdexcept>

namespace placerec::detail
{
namespace
{
constexpr float kInf = std::numeric_limits<float>::infinity();

void rowsPortable(const DistanceRows& d, std::vector<NearestTwo>& out)
{
	for (Eigen::Index i = 0; i < d.rows(); i++)
	{
		NearestTwo& n = out[size_t(i)];
		const float* row = d.row(i);
		for (Eigen::Index j = 0; j < d.cols(); j++) n.offer(row[j], size_t(j));
	}
}

void columnsPortable(const DistanceRows& d, std::vector<Eigen::Index>& out)
{
	std::vector<float> nearest(size_t(d.cols()), kInf);
	for (Eigen::Index i = 0; i < d.rows(); i++)
	{
		const float* row = d.row(i);
		for (Eigen::Index j = 0; j < d.cols(); j++)
			if (row[j] < nearest[size_t(j)])
			{
				nearest[size_t(j)] = row[j];
				out[size_t(j)] = i;
			}
	}
}

/** Lane l sees columns l, l + 16, ... in order, as NearestTwo::offer would;
 * the row's nearest is the smallest lane best (the lowest column of
 * equals), its second the smallest of the other lanes' bests and that
 * lane's second. Columns past cols() read as infinity. */
__attribute__((target("avx512f"))) void rowsAvx512(const DistanceRows& d, std::vector<NearestTwo>& out)
{
	const Eigen::Index cols = d.cols();
	const __m512i step = _mm512_set1_epi32(16), lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
	const __m512 inf = _mm512_set1_ps(kInf);
	alignas(64) float best_l[16], second_l[16];
	alignas(64) int32_t arg_l[16];
	for (Eigen::Index i = 0; i < d.rows(); i++)
	{
		const float* row = d.row(i);
		__m512 best = inf, second = inf;
		__m512i arg = _mm512_setzero_si512(), column = lane;
		for (Eigen::Index j = 0; j < cols; j += 16)
		{
			const Eigen::Index left = cols - j;
			const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
			const __m512 v = _mm512_mask_loadu_ps(inf, valid, row + j);
			const __mmask16 below_best = _mm512_cmp_ps_mask(v, best, _CMP_LT_OQ);
			const __mmask16 below_second = _mm512_cmp_ps_mask(v, second, _CMP_LT_OQ);
			// offer(): a new best pushes the old one to second; else a value
			// below the second replaces it.
			second = _mm512_mask_blend_ps(below_best, _mm512_mask_blend_ps(below_second, second, v), best);
			best = _mm512_mask_blend_ps(below_best, best, v);
			arg = _mm512_mask_blend_epi32(below_best, arg, column);
			column = _mm512_add_epi32(column, step);
		}
		_mm512_store_ps(best_l, best);
		_mm512_store_ps(second_l, second);
		_mm512_store_si512(arg_l, arg);
		int chosen = 0;
		for (int l = 1; l < 16; l++)
			if (best_l[l] < best_l[chosen] || (best_l[l] == best_l[chosen] && arg_l[l] < arg_l[chosen])) chosen = l;
		NearestTwo& n = out[size_t(i)];
		n.best = best_l[chosen];
		n.arg = size_t(arg_l[chosen]);
		n.second = second_l[chosen];
		for (int l = 0; l < 16; l++)
			if (l != chosen && best_l[l] < n.second) n.second = best_l[l];
		if (!n.found()) n = NearestTwo{};
	}
}

__attribute__((target("avx512f"))) void columnsAvx512(const DistanceRows& d, std::vector<Eigen::Index>& out)
{
	const Eigen::Index cols = d.cols();
	std::vector<int32_t> best_row(size_t(cols) + 16, -1);
	std::vector<float> nearest(size_t(cols) + 16, kInf);
	for (Eigen::Index i = 0; i < d.rows(); i++)
	{
		const float* row = d.row(i);
		const __m512i this_row = _mm512_set1_epi32(int32_t(i));
		for (Eigen::Index j = 0; j < cols; j += 16)
		{
			const Eigen::Index left = cols - j;
			const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
			const __m512 v = _mm512_maskz_loadu_ps(valid, row + j);
			const __m512 n = _mm512_loadu_ps(nearest.data() + j);
			// Strictly below: the first row of equals keeps the column.
			const __mmask16 below = _mm512_mask_cmp_ps_mask(valid, v, n, _CMP_LT_OQ);
			_mm512_storeu_ps(nearest.data() + j, _mm512_mask_blend_ps(below, n, v));
			const __m512i r = _mm512_loadu_si512(best_row.data() + j);
			_mm512_storeu_si512(best_row.data() + j, _mm512_mask_blend_epi32(below, r, this_row));
		}
	}
	for (Eigen::Index j = 0; j < cols; j++) out[size_t(j)] = best_row[size_t(j)];
}

bool useAvx512(NearestKernel kernel)
{
	if (kernel == NearestKernel::Best) kernel = fastestKernel();
	if (!kernelAvailable(kernel)) throw std::invalid_argument("nearest-in-rows kernel not available on this CPU");
	// AVX2 machines scan as the portable kernel does (the same results).
	return kernel == NearestKernel::Avx512;
}
}  // namespace

void nearestTwoOfRows(const DistanceRows& d, std::vector<NearestTwo>& out, NearestKernel kernel)
{
	out.assign(size_t(d.rows()), NearestTwo{});
	if (d.cols() == 0) return;
	if (useAvx512(kernel))
		rowsAvx512(d, out);
	else
		rowsPortable(d, out);
}

void nearestRowOfColumns(const DistanceRows& d, std::vector<Eigen::Index>& out, NearestKernel kernel)
{
	out.assign(size_t(d.cols()), -1);
	if (d.rows() == 0) return;
	if (useAvx512(kernel))
		columnsAvx512(d, out);
	else
		columnsPortable(d, out);
}

}  // namespace placerec::detail
