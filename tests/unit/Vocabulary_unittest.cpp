/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/bow/Vocabulary.h>
#include <placerec/io/InputError.h>

#include <random>

#include "TestData.h"
#include "bow/NearestCentre.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
/** `clusters` planted centres in `dim` dimensions, `per` noisy points each. */
DescriptorMatrix planted(int clusters, int dim, int per, float noise, uint64_t seed, DescriptorMatrix& truth)
{
	std::mt19937_64 rng(seed);
	std::uniform_real_distribution<float> u(0.f, 10.f);
	std::normal_distribution<float> g(0.f, noise);
	truth.resize(clusters, dim);
	for (int c = 0; c < clusters; c++)
		for (int j = 0; j < dim; j++) truth(c, j) = u(rng);
	DescriptorMatrix data(clusters * per, dim);
	for (int c = 0; c < clusters; c++)
		for (int p = 0; p < per; p++)
			for (int j = 0; j < dim; j++) data(c * per + p, j) = truth(c, j) + g(rng);
	return data;
}

uint32_t bruteNearest(const DescriptorMatrix& centres, const Eigen::RowVectorXf& x)
{
	Eigen::Index best;
	(centres.rowwise() - x).rowwise().squaredNorm().minCoeff(&best);
	return uint32_t(best);
}
}  // namespace

TEST(KMeans, RecoversPlantedClusters)
{
	DescriptorMatrix truth;
	const DescriptorMatrix data = planted(25, 16, 80, 0.1f, 1, truth);
	const DescriptorMatrix centres = kMeans(data, 25, 50, 1e-4, 7);
	ASSERT_EQ(centres.rows(), 25);
	// Every planted centre has a learnt one within the noise (0.1 x sqrt(16)
	// per point, averaged over 80 points), and vice versa.
	for (int c = 0; c < 25; c++)
	{
		const Eigen::RowVectorXf t = truth.row(c);
		EXPECT_LT((centres.rowwise() - t).rowwise().norm().minCoeff(), 0.1f) << "planted centre " << c;
		const Eigen::RowVectorXf l = centres.row(c);
		EXPECT_LT((truth.rowwise() - l).rowwise().norm().minCoeff(), 0.1f) << "learnt centre " << c;
	}
	EXPECT_EQ(kMeans(data, 25, 50, 1e-4, 7), centres) << "deterministic for a seed";
}

TEST(Vocabulary, QuantisationIsTheExactNearestWord)
{
	DescriptorMatrix truth;
	const DescriptorMatrix data = planted(40, 64, 30, 1.0f, 2, truth);
	const Vocabulary vocab(kMeans(data, 40, 20, 1e-3, 3), "vdlsd");
	const auto words = vocab.quantise(data);
	for (Eigen::Index i = 0; i < data.rows(); i++)
		ASSERT_EQ(words[size_t(i)], bruteNearest(vocab.centres(), data.row(i))) << "descriptor " << i;
	const WordIds z = vocab.appearance(data.topRows(100));
	EXPECT_TRUE(std::is_sorted(z.begin(), z.end()));
	EXPECT_LE(z.size(), 40u);
	EXPECT_THROW(vocab.quantise(DescriptorMatrix::Zero(3, 32)), std::invalid_argument);
	EXPECT_TRUE(vocab.quantise(DescriptorMatrix(0, 64)).empty());
}

// The AVX kernels against Eigen's products and against brute force, on
// sizes that fill neither their tiles (6 or 12 descriptors), their
// 192-descriptor chunks nor their panels (16 or 32 centres); SIFT's length
// and odd ones.
TEST(Vocabulary, AvxKernelsFindTheNearestCentreAsEigenDoes)
{
	using detail::NearestKernel;
	std::mt19937_64 rng(5);
	std::uniform_real_distribution<float> u(0.f, 1.f);
	const std::vector<NearestKernel> kernels = detail::availableKernels();
	for (const auto& [n, k, d] : {std::tuple{1000, 1003, 128}, std::tuple{5, 17, 37}, std::tuple{389, 1, 64}})
	{
		SCOPED_TRACE(std::to_string(n) + " descriptors, " + std::to_string(k) + " centres of " + std::to_string(d));
		DescriptorMatrix data(n, d), centres(k, d);
		for (int i = 0; i < n * d; i++) data.data()[i] = u(rng);
		for (int i = 0; i < k * d; i++) centres.data()[i] = u(rng);
		const Eigen::VectorXf norms = centres.rowwise().squaredNorm();
		const auto packed = detail::packCentres(centres);
		for (const NearestKernel kernel : kernels)
		{
			SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
			std::vector<uint32_t> words;
			std::vector<float> d2;
			detail::nearestCentres(data, centres, norms, packed, words, &d2, kernel);
			ASSERT_EQ(words.size(), size_t(n));
			for (int i = 0; i < n; i++)
			{
				const uint32_t truth = bruteNearest(centres, data.row(i));
				const float truth_d2 = (centres.row(truth) - data.row(i)).squaredNorm();
				// Float rounding may pick the other of two centres at the same
				// distance (to 1e-4); any other answer is wrong.
				ASSERT_LT(words[size_t(i)], uint32_t(k)) << "descriptor " << i;
				EXPECT_NEAR((centres.row(words[size_t(i)]) - data.row(i)).squaredNorm(), truth_d2, 1e-4f * truth_d2)
					<< "descriptor " << i;
				EXPECT_NEAR(d2[size_t(i)], truth_d2, 1e-3f * truth_d2 + 1e-5f) << "descriptor " << i;
			}
		}
	}
	std::printf("nearest-centre kernels checked: %zu of 3 (portable, AVX2, AVX-512)\n", kernels.size());
	if (kernels.size() < 3) GTEST_SKIP() << "this CPU lacks AVX2 or AVX-512: only " << kernels.size() << " kernels ran";
}

// The AVX kernels sum each score in the same order and keep the first of
// equal centres: a machine with AVX2 alone quantises (and trains k-means)
// to the same words and distances as one with AVX-512.
TEST(Vocabulary, TheAvxKernelsAgreeBitForBit)
{
	using detail::NearestKernel;
	if (!detail::kernelAvailable(NearestKernel::Avx2) || !detail::kernelAvailable(NearestKernel::Avx512))
		GTEST_SKIP() << "this CPU lacks AVX2 or AVX-512";
	std::mt19937_64 rng(9);
	std::uniform_real_distribution<float> u(0.f, 1.f);
	DescriptorMatrix data(777, 128), centres(1003, 128);
	for (Eigen::Index i = 0; i < data.size(); i++) data.data()[i] = u(rng);
	for (Eigen::Index i = 0; i < centres.size(); i++) centres.data()[i] = u(rng);
	// Planted ties: copies of earlier centres, which must never win.
	for (int c = 1000; c < 1003; c++) centres.row(c) = centres.row(c - 1000);
	const Eigen::VectorXf norms = centres.rowwise().squaredNorm();
	const auto packed = detail::packCentres(centres);
	std::vector<uint32_t> w2, w512;
	std::vector<float> d2, d512;
	detail::nearestCentres(data, centres, norms, packed, w2, &d2, NearestKernel::Avx2);
	detail::nearestCentres(data, centres, norms, packed, w512, &d512, NearestKernel::Avx512);
	for (size_t i = 0; i < w2.size(); i++)
	{
		ASSERT_EQ(w2[i], w512[i]) << "descriptor " << i;
		ASSERT_EQ(d2[i], d512[i]) << "descriptor " << i;
		ASSERT_LT(w2[i], 1000u) << "descriptor " << i;
	}
}

TEST(Vocabulary, FileRoundTripIsExactAndKeepsTheId)
{
	DescriptorMatrix truth;
	const Vocabulary v(kMeans(planted(10, 8, 20, 0.2f, 4, truth), 10, 20, 1e-3, 5), "sift");
	TempDir dir;
	saveVocabulary(dir.file("v.voc"), v);
	const Vocabulary back = loadVocabulary(dir.file("v.voc"), "sift", 8);
	EXPECT_EQ(back.centres(), v.centres());
	EXPECT_EQ(back.id(), v.id());
	EXPECT_EQ(v.id().rfind("sift:", 0), 0u);
	EXPECT_NE(Vocabulary(v.centres() * 2.0f, "sift").id(), v.id());
}

TEST(Vocabulary, BadFilesAndDataAreErrors)
{
	DescriptorMatrix truth;
	const DescriptorMatrix data = planted(10, 8, 20, 0.2f, 6, truth);
	const Vocabulary v(kMeans(data, 10, 20, 1e-3, 5), "vdlsd");
	TempDir dir;
	saveVocabulary(dir.file("v.voc"), v);
	const std::string bytes = readFile(dir.file("v.voc"));
	auto expect = [&](const std::string& name, const std::string& content, const std::string& what,
					  const std::string& kind = "vdlsd", int length = 8) {
		writeFile(dir.file(name), content);
		const std::string msg = inputErrorMessage([&] { loadVocabulary(dir.file(name), kind, length); });
		EXPECT_NE(msg.find(dir.file(name)), std::string::npos) << msg;
		EXPECT_NE(msg.find(what), std::string::npos) << msg;
	};
	expect("cut.voc", bytes.substr(0, bytes.size() - 9), "truncated");
	std::string flipped = bytes;
	flipped[bytes.size() - 3] ^= 1;
	expect("flip.voc", flipped, "checksum");
	std::string version = bytes;
	version[8] = 2;
	expect("ver.voc", version, "version 2");
	expect("len.voc", bytes, "trained for descriptor length 8, expected 64", "vdlsd", 64);
	expect("kind.voc", bytes, "expected 'sift'", "sift", 8);

	EXPECT_THROW(kMeans(data.topRows(5), 10, 10, 1e-3, 1), std::invalid_argument);
	DescriptorMatrix nan = data;
	nan(3, 2) = std::numeric_limits<float>::quiet_NaN();
	EXPECT_THROW(kMeans(nan, 10, 10, 1e-3, 1), std::invalid_argument);
}

// Found by the ModelFiles fuzz target: a vocabulary file of no words read
// its empty centres through a null pointer; it is now refused.
TEST(Vocabulary, AFileOfNoWordsIsAnError)
{
	TempDir dir;
	saveVocabulary(dir.file("empty.voc"), Vocabulary(DescriptorMatrix(0, 8), "vdlsd"));
	const std::string msg = inputErrorMessage([&] { loadVocabulary(dir.file("empty.voc"), "vdlsd"); });
	EXPECT_NE(msg.find(dir.file("empty.voc")), std::string::npos) << msg;
	EXPECT_NE(msg.find("holds no words"), std::string::npos) << msg;
}
