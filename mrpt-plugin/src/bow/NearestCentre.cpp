/* Multi-sensor place recognition (placerec). */
// Three implementations of the nearest-centre search, the fastest the CPU
// runs chosen at run time:
// - portable: Eigen's matrix product of a block of descriptors with all
//   centres, then the argmin of |c|^2 - 2 x.c. Eigen is compiled for the
//   baseline x86-64 (SSE2): ~30 G multiply-adds/s on two cores here.
// - AVX2 + FMA: a 6-descriptor x 16-centre register tile (12 accumulators
//   of 8 floats, the classic GEMM micro-kernel shape for 16 vector
//   registers); AVX-512: 12 descriptors x 32 centres (24 accumulators of
//   16 floats out of 32 registers). Their epilogue folds the argmin in, so
//   the N x k score matrix never exists. Centres are packed in panels of
//   16, dimension-major; a thread takes 192 descriptors at a time and
//   sweeps them over 64 panels (512 KB at 128 dimensions: they stay in L2)
//   before the next 64.
// |x|^2 is the same for every centre, so it is added only to the winner.
#include "NearestCentre.h"

#include <immintrin.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace placerec::detail
{
namespace
{
constexpr int kLanes = PackedCentres::kPanelWidth;	 // centres a panel
constexpr int kRows = 6;  // descriptors a micro-kernel
constexpr int kRowChunk = 32 * kRows;  // descriptors a thread takes at a time
constexpr size_t kPanelChunk = 64;	// panels swept before the next ones

void portableNearest(
	const DescriptorMatrix& data, const DescriptorMatrix& centres, const Eigen::VectorXf& centre_norms,
	std::vector<uint32_t>& word, std::vector<float>* dist2)
{
	const Eigen::Index n = data.rows();
	// 128 descriptors a block: the score block (128 x k floats) stays in cache.
	constexpr Eigen::Index kBlock = 128;
#pragma omp parallel
	{
		DescriptorMatrix dots;	// row-major: each descriptor's scores are contiguous
#pragma omp for schedule(dynamic)
		for (Eigen::Index b = 0; b < n; b += kBlock)
		{
			const Eigen::Index rows = std::min(kBlock, n - b);
			dots.noalias() = data.middleRows(b, rows) * centres.transpose();
			for (Eigen::Index r = 0; r < rows; r++)
			{
				Eigen::Index best = 0;
				float s = std::numeric_limits<float>::infinity();
				for (Eigen::Index c = 0; c < dots.cols(); c++)
				{
					const float v = centre_norms[c] - 2.0f * dots(r, c);
					if (v < s)
					{
						s = v;
						best = c;
					}
				}
				word[size_t(b + r)] = uint32_t(best);
				if (dist2) (*dist2)[size_t(b + r)] = std::max(0.0f, s + data.row(b + r).squaredNorm());
			}
		}
	}
}

/** The running best of `Rows` descriptors, per lane of the 16. */
template <int Rows>
struct alignas(64) TileBest
{
	float value[Rows][kLanes];
	int32_t index[Rows][kLanes];
};

/** x.c for 6 descriptors (rows of `x`, `stride` floats apart) and one panel
 * of 16 centres (two halves of 8), folded into the tile's best. */
__attribute__((target("avx2,fma"))) void microKernel(
	const float* x, size_t stride, const float* panel, int d, const float* norms, int32_t first_centre,
	TileBest<kRows>& best)
{
	__m256 acc0[kRows], acc1[kRows];
#pragma GCC unroll 6
	for (int r = 0; r < kRows; r++) acc0[r] = acc1[r] = _mm256_setzero_ps();
	for (int t = 0; t < d; t++)
	{
		const __m256 b0 = _mm256_load_ps(panel + t * kLanes), b1 = _mm256_load_ps(panel + t * kLanes + 8);
#pragma GCC unroll 6
		for (int r = 0; r < kRows; r++)
		{
			const __m256 a = _mm256_broadcast_ss(x + size_t(r) * stride + size_t(t));
			acc0[r] = _mm256_fmadd_ps(a, b0, acc0[r]);
			acc1[r] = _mm256_fmadd_ps(a, b1, acc1[r]);
		}
	}
	const __m256 minus2 = _mm256_set1_ps(-2.0f);
	const __m256 n0 = _mm256_load_ps(norms), n1 = _mm256_load_ps(norms + 8);
	const __m256 i0 = _mm256_castsi256_ps(
		_mm256_add_epi32(_mm256_set1_epi32(first_centre), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
	const __m256 i1 = _mm256_castsi256_ps(_mm256_add_epi32(_mm256_castps_si256(i0), _mm256_set1_epi32(8)));
#pragma GCC unroll 6
	for (int r = 0; r < kRows; r++)
	{
		// Lanes hold different centres: each half keeps its own best. The
		// indices are blended as floats (blendv has no integer form in AVX2).
		float* value = best.value[r];
		float* index = reinterpret_cast<float*>(best.index[r]);
		const __m256 v0 = _mm256_fmadd_ps(minus2, acc0[r], n0), v1 = _mm256_fmadd_ps(minus2, acc1[r], n1);
		const __m256 b0 = _mm256_load_ps(value), b1 = _mm256_load_ps(value + 8);
		const __m256 better0 = _mm256_cmp_ps(v0, b0, _CMP_LT_OQ), better1 = _mm256_cmp_ps(v1, b1, _CMP_LT_OQ);
		_mm256_store_ps(value, _mm256_blendv_ps(b0, v0, better0));
		_mm256_store_ps(value + 8, _mm256_blendv_ps(b1, v1, better1));
		_mm256_store_ps(index, _mm256_blendv_ps(_mm256_load_ps(index), i0, better0));
		_mm256_store_ps(index + 8, _mm256_blendv_ps(_mm256_load_ps(index + 8), i1, better1));
	}
}

/** The AVX-512 tile: 12 descriptors x 32 centres (two panels), 24
 * accumulators of 16 floats out of 32 registers. */
constexpr int kRows512 = 12;

__attribute__((target("avx512f"))) void microKernel512(
	const float* x, size_t stride, const float* panel, int d, const float* norms, int32_t first_centre,
	TileBest<kRows512>& best)
{
	__m512 acc0[kRows512], acc1[kRows512];
#pragma GCC unroll 12
	for (int r = 0; r < kRows512; r++) acc0[r] = acc1[r] = _mm512_setzero_ps();
	const float* second = panel + size_t(d) * kLanes;  // the next panel
	for (int t = 0; t < d; t++)
	{
		const __m512 b0 = _mm512_load_ps(panel + t * kLanes), b1 = _mm512_load_ps(second + t * kLanes);
#pragma GCC unroll 12
		for (int r = 0; r < kRows512; r++)
		{
			const __m512 a = _mm512_set1_ps(x[size_t(r) * stride + size_t(t)]);
			acc0[r] = _mm512_fmadd_ps(a, b0, acc0[r]);
			acc1[r] = _mm512_fmadd_ps(a, b1, acc1[r]);
		}
	}
	const __m512 minus2 = _mm512_set1_ps(-2.0f);
	const __m512 n0 = _mm512_load_ps(norms), n1 = _mm512_load_ps(norms + kLanes);
	const __m512i i0 = _mm512_add_epi32(
		_mm512_set1_epi32(first_centre), _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
	const __m512i i1 = _mm512_add_epi32(i0, _mm512_set1_epi32(kLanes));
#pragma GCC unroll 12
	for (int r = 0; r < kRows512; r++)
	{
		// The panels in order, strictly better only: ties keep the lower index.
		const __m512 v0 = _mm512_fmadd_ps(minus2, acc0[r], n0), v1 = _mm512_fmadd_ps(minus2, acc1[r], n1);
		__m512 b = _mm512_load_ps(best.value[r]);
		const __mmask16 m0 = _mm512_cmp_ps_mask(v0, b, _CMP_LT_OQ);
		b = _mm512_mask_mov_ps(b, m0, v0);
		const __mmask16 m1 = _mm512_cmp_ps_mask(v1, b, _CMP_LT_OQ);
		_mm512_store_ps(best.value[r], _mm512_mask_mov_ps(b, m1, v1));
		__m512i idx = _mm512_load_si512(best.index[r]);
		idx = _mm512_mask_mov_epi32(idx, m0, i0);
		_mm512_store_si512(best.index[r], _mm512_mask_mov_epi32(idx, m1, i1));
	}
}

/** The tiled search: `Rows` descriptors at a time against `Panels` panels
 * at a time, by `kernel`. The driver itself is plain code; only the
 * kernels use AVX. */
template <int Rows, size_t Panels>
void tiledNearest(
	const DescriptorMatrix& data, const PackedCentres& packed, std::vector<uint32_t>& word,
	std::vector<float>* dist2,
	void (*kernel)(const float*, size_t, const float*, int, const float*, int32_t, TileBest<Rows>&))
{
	static_assert(kRowChunk % Rows == 0 && kPanelChunk % Panels == 0, "chunks hold whole tiles");
	const Eigen::Index n = data.rows();
	const int d = packed.d;
	const size_t panels = packed.norms.size() / kLanes;	 // a multiple of 2 (packCentres)
#pragma omp parallel
	{
		std::vector<TileBest<Rows>> tiles(kRowChunk / Rows);
		std::vector<float> padded(static_cast<size_t>(Rows) * static_cast<size_t>(d));	// a last, partial tile of descriptors
#pragma omp for schedule(dynamic)
		for (Eigen::Index r0 = 0; r0 < n; r0 += kRowChunk)
		{
			const int rows = int(std::min<Eigen::Index>(kRowChunk, n - r0));
			const int groups = (rows + Rows - 1) / Rows;
			for (int g = 0; g < groups; g++)
			{
				std::fill(&tiles[g].value[0][0], &tiles[g].value[0][0] + Rows * kLanes,
						  std::numeric_limits<float>::infinity());
				std::fill(&tiles[g].index[0][0], &tiles[g].index[0][0] + Rows * kLanes, 0);
			}
			if (rows % Rows)
			{
				const int first = (groups - 1) * Rows, left = rows - first;
				std::fill(padded.begin(), padded.end(), 0.0f);
				for (int r = 0; r < left; r++)
					std::copy_n(data.row(r0 + first + r).data(), d, padded.data() + size_t(r) * d);
			}
			for (size_t p0 = 0; p0 < panels; p0 += kPanelChunk)
			{
				const size_t p1 = std::min(panels, p0 + kPanelChunk);
				for (int g = 0; g < groups; g++)
				{
					const bool partial = (g + 1) * Rows > rows;
					const float* x = partial ? padded.data() : data.row(r0 + g * Rows).data();
					for (size_t p = p0; p < p1; p += Panels)
						kernel(
							x, size_t(d), packed.panels.data() + p * size_t(d) * kLanes, d,
							packed.norms.data() + p * kLanes, int32_t(p * kLanes), tiles[g]);
				}
			}
			for (int r = 0; r < rows; r++)
			{
				const TileBest<Rows>& t = tiles[r / Rows];
				const int row = r % Rows;
				int lane = 0;
				for (int l = 1; l < kLanes; l++)
					if (t.value[row][l] < t.value[row][lane] ||
						(t.value[row][l] == t.value[row][lane] && t.index[row][l] < t.index[row][lane]))
						lane = l;
				const size_t i = size_t(r0 + r);
				word[i] = uint32_t(t.index[row][lane]);
				if (dist2) (*dist2)[i] = std::max(0.0f, t.value[row][lane] + data.row(Eigen::Index(i)).squaredNorm());
			}
		}
	}
}
}  // namespace

PackedCentres packCentres(const DescriptorMatrix& centres)
{
	PackedCentres p;
	p.k = uint32_t(centres.rows());
	p.d = int(centres.cols());
	// An even number of panels: the AVX-512 tile takes two at a time.
	const size_t panels = ((p.k + 2 * kLanes - 1) / (2 * kLanes)) * 2;
	p.panels.assign(panels * size_t(p.d) * kLanes, 0.0f);
	p.norms.assign(panels * kLanes, std::numeric_limits<float>::infinity());
	for (uint32_t c = 0; c < p.k; c++)
	{
		const size_t panel = c / kLanes, lane = c % kLanes;
		for (int t = 0; t < p.d; t++) p.panels[(panel * size_t(p.d) + size_t(t)) * kLanes + lane] = centres(c, t);
		p.norms[c] = centres.row(c).squaredNorm();
	}
	return p;
}

bool kernelAvailable(NearestKernel kernel)
{
	static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
	static const bool avx512 = __builtin_cpu_supports("avx512f");
	switch (kernel)
	{
		case NearestKernel::Avx2: return avx2;
		case NearestKernel::Avx512: return avx512;
		default: return true;
	}
}

std::vector<NearestKernel> availableKernels()
{
	std::vector<NearestKernel> kernels = {NearestKernel::Portable};
	for (const NearestKernel k : {NearestKernel::Avx2, NearestKernel::Avx512})
		if (kernelAvailable(k)) kernels.push_back(k);
	return kernels;
}

NearestKernel fastestKernel()
{
	return kernelAvailable(NearestKernel::Avx512) ? NearestKernel::Avx512
		: kernelAvailable(NearestKernel::Avx2)	  ? NearestKernel::Avx2
												  : NearestKernel::Portable;
}

const char* kernelName(NearestKernel kernel)
{
	switch (kernel)
	{
		case NearestKernel::Avx512: return "avx512";
		case NearestKernel::Avx2: return "avx2";
		case NearestKernel::Portable: return "portable";
		default: return "best";
	}
}

void nearestCentres(
	const DescriptorMatrix& data, const DescriptorMatrix& centres, const Eigen::VectorXf& centre_norms,
	const PackedCentres& packed, std::vector<uint32_t>& word, std::vector<float>* dist2, NearestKernel kernel)
{
	word.resize(size_t(data.rows()));
	if (dist2) dist2->resize(size_t(data.rows()));
	if (data.rows() == 0) return;
	const bool packed_ok = packed.k == uint32_t(centres.rows()) && packed.d == centres.cols() && packed.k > 0;
	if (kernel == NearestKernel::Best) kernel = packed_ok ? fastestKernel() : NearestKernel::Portable;
	if (kernel != NearestKernel::Portable && (!packed_ok || !kernelAvailable(kernel)))
		throw std::invalid_argument("nearest-centre kernel not available here, or centres not packed for it");
	if (kernel == NearestKernel::Avx512)
		tiledNearest<kRows512, 2>(data, packed, word, dist2, microKernel512);
	else if (kernel == NearestKernel::Avx2)
		tiledNearest<kRows, 1>(data, packed, word, dist2, microKernel);
	else
		portableNearest(data, centres, centre_norms, word, dist2);
}

}  // namespace placerec::detail
