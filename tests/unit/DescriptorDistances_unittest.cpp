/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>

#include "verify/DescriptorDistances.h"

using namespace placerec;
using detail::NearestKernel;

namespace
{

DescriptorMatrix histograms(int rows, int dim, std::mt19937_64& rng)
{
	// VD-LSD-like: non-negative, most bins empty.
	std::uniform_real_distribution<float> u(0.f, 1.f);
	DescriptorMatrix x(rows, dim);
	for (int i = 0; i < rows * dim; i++)
	{
		const float v = u(rng);
		x.data()[i] = v < 0.7f ? 0.0f : v;
	}
	return x;
}
}  // namespace

// Every kernel against the definition, in double precision: sizes that fill
// no tile, exactly one, and leave partial tiles of rows and of panels; the
// descriptor lengths of VD-LSD (64 and 243) and SIFT (128).
TEST(DescriptorDistances, EveryKernelGivesTheSquaredDistancesOfTheDefinition)
{
	std::mt19937_64 rng(17);
	for (const auto& [nq, nm, dim] : {std::tuple{1, 2, 5}, std::tuple{12, 32, 64}, std::tuple{13, 33, 243},
									  std::tuple{200, 1, 128}, std::tuple{385, 207, 243}})
	{
		SCOPED_TRACE(std::to_string(nq) + " x " + std::to_string(nm) + " descriptors of " + std::to_string(dim));
		const DescriptorMatrix q = histograms(nq, dim, rng), m = histograms(nm, dim, rng);
		for (const NearestKernel kernel : detail::availableKernels())
		{
			SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
			detail::DistanceRows d;
			detail::squaredDistances(q, m, d, kernel);
			ASSERT_EQ(d.rows(), nq);
			ASSERT_EQ(d.cols(), nm);
			ASSERT_GE(d.stride(), size_t(nm));
			for (int i = 0; i < nq; i++)
				for (int j = 0; j < nm; j++)
				{
					const double truth = (q.row(i).cast<double>() - m.row(j).cast<double>()).squaredNorm();
					ASSERT_NEAR(d.row(i)[j], truth, 1e-5 * (q.row(i).squaredNorm() + m.row(j).squaredNorm()) + 1e-6)
						<< "query " << i << ", match " << j;
				}
		}
	}
}

// A descriptor against itself is 0, never a rounding error below it: the
// ratio test divides by the second-nearest distance.
TEST(DescriptorDistances, TheSameDescriptorIsAtDistanceZero)
{
	std::mt19937_64 rng(3);
	const DescriptorMatrix q = histograms(40, 243, rng);
	for (const NearestKernel kernel : detail::availableKernels())
	{
		SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
		detail::DistanceRows d;
		detail::squaredDistances(q, q, d, kernel);
		for (int i = 0; i < 40; i++)
		{
			EXPECT_GE(d.row(i)[i], 0.0f);
			EXPECT_LT(d.row(i)[i], 1e-4f) << "descriptor " << i;
			for (int j = 0; j < 40; j++) EXPECT_GE(d.row(i)[j], 0.0f);
		}
	}
}

TEST(DescriptorDistances, DescriptorsOfDifferentLengthsAreAnError)
{
	std::mt19937_64 rng(1);
	detail::DistanceRows d;
	EXPECT_THROW(detail::squaredDistances(histograms(3, 64, rng), histograms(3, 243, rng), d), std::invalid_argument);
}

TEST(DescriptorDistances, NoDescriptorsGiveAnEmptyMatrix)
{
	std::mt19937_64 rng(2);
	detail::DistanceRows d;
	detail::squaredDistances(DescriptorMatrix(0, 64), histograms(5, 64, rng), d);
	EXPECT_EQ(d.rows(), 0);
	EXPECT_EQ(d.cols(), 5);
	detail::squaredDistances(histograms(5, 64, rng), DescriptorMatrix(0, 64), d);
	EXPECT_EQ(d.rows(), 5);
	EXPECT_EQ(d.cols(), 0);
}

// The AVX kernels sum each distance in the same order (one fused
// multiply-add a dimension, then |q|^2 + |m|^2 - 2 q.m): a machine with
// AVX2 alone matches the same features as one with AVX-512.
TEST(DescriptorDistances, TheAvxKernelsAgreeBitForBit)
{
	if (!detail::kernelAvailable(NearestKernel::Avx2) || !detail::kernelAvailable(NearestKernel::Avx512))
		GTEST_SKIP() << "this CPU lacks AVX2 or AVX-512";
	std::mt19937_64 rng(11);
	const DescriptorMatrix q = histograms(131, 243, rng), m = histograms(77, 243, rng);
	detail::DistanceRows a, b;
	detail::squaredDistances(q, m, a, NearestKernel::Avx2);
	detail::squaredDistances(q, m, b, NearestKernel::Avx512);
	for (int i = 0; i < q.rows(); i++)
		for (int j = 0; j < m.rows(); j++) ASSERT_EQ(a.row(i)[j], b.row(i)[j]) << "query " << i << ", match " << j;
}
