/* Multi-sensor place recognition (placerec). */
#pragma once
// The nearest word centre of many descriptors: the inner loop of k-means
// training and of exact quantisation (N x k distances of d dimensions).

#include <placerec/bow/Vocabulary.h>

#include <cstdint>
#include <new>
#include <vector>

namespace placerec::detail
{
/** 64-byte aligned storage: the kernel's aligned loads of a panel. */
template <class T>
struct CacheLineAllocator
{
	using value_type = T;
	CacheLineAllocator() = default;
	template <class U>
	CacheLineAllocator(const CacheLineAllocator<U>&)
	{
	}
	T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
	void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(64)); }
	bool operator==(const CacheLineAllocator&) const { return true; }
	bool operator!=(const CacheLineAllocator&) const { return false; }
};

/** Word centres packed for the AVX kernels: an even number of panels of 16
 * centres, each panel dimension-major (16 floats a dimension), the last
 * ones padded with centres no descriptor can be nearest to. */
struct PackedCentres
{
	/** Centres a panel. */
	static constexpr int kPanelWidth = 16;
	uint32_t k = 0;
	int d = 0;
	/** Panel p, dimension t, lane l at (p * d + t) * 16 + l. */
	std::vector<float, CacheLineAllocator<float>> panels;
	/** |c|^2 per padded centre (+inf for padding). */
	std::vector<float, CacheLineAllocator<float>> norms;
};
PackedCentres packCentres(const DescriptorMatrix& centres);

/** The implementations of nearestCentres(). */
enum class NearestKernel
{
	Best,  ///< the fastest this CPU runs
	Portable,  ///< Eigen's matrix products (the tests' oracle)
	Avx2,  ///< AVX2 + FMA, 6 descriptors x 16 centres a tile
	Avx512	///< AVX-512, 12 descriptors x 32 centres a tile
};
/** Whether this CPU runs `kernel` (checked once). */
bool kernelAvailable(NearestKernel kernel);
/** The fastest kernel this CPU runs: AVX-512, else AVX2, else Portable. */
NearestKernel fastestKernel();
/** Every kernel this CPU runs, Portable first (the tests' loop over them). */
std::vector<NearestKernel> availableKernels();
/** "avx512", "avx2", "portable" ("best" for Best): what a trained model's
 * manifest records, since k-means rounds by the kernel. */
const char* kernelName(NearestKernel kernel);

/** word[i] = argmin_c |x_i - c|^2 and, when dist2 is given, that squared
 * distance, for every row of `data`, on all cores. The AVX kernels need
 * `packed` = packCentres(centres). Throws std::invalid_argument when a
 * kernel asked for by name cannot run. */
void nearestCentres(
	const DescriptorMatrix& data, const DescriptorMatrix& centres, const Eigen::VectorXf& centre_norms,
	const PackedCentres& packed, std::vector<uint32_t>& word, std::vector<float>* dist2,
	NearestKernel kernel = NearestKernel::Best);

}  // namespace placerec::detail
