/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/bow/VocabularyTree.h>
#include <placerec/features/SiftExtractor.h>

#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "TestData.h"

using namespace placerec;
using placerec::test::mrptDataset;

namespace
{
DescriptorMatrix siftOf(const std::vector<std::string>& images)
{
	SiftOptions o;
	o.max_features = 3000;
	o.min_size_px = 0;
	const SiftExtractor x(o);
	DescriptorMatrix all(0, 128);
	for (const auto& name : images)
	{
		const auto f = x.extract(cv::imread(mrptDataset("stereo-calib/" + name), cv::IMREAD_GRAYSCALE));
		all.conservativeResize(all.rows() + f.descriptors.rows(), 128);
		all.bottomRows(f.descriptors.rows()) = f.descriptors;
	}
	return all;
}
}  // namespace

// The fast quantiser against the exact one, on real SIFT descriptors: a
// vocabulary trained on some images, queried with others.
TEST(VocabularyTree, AgreesWithExactQuantisationOnRealSift)
{
	const DescriptorMatrix train =
		siftOf({"0_left.jpg", "0_right.jpg", "1_left.jpg", "1_right.jpg", "2_left.jpg", "2_right.jpg"});
	const DescriptorMatrix query = siftOf({"3_left.jpg", "3_right.jpg"});
	ASSERT_GT(train.rows(), 1000);
	ASSERT_GT(query.rows(), 300);
	const Vocabulary vocab(kMeans(train, 400, 10, 1e-3, 1), "sift");
	const auto exact = vocab.quantise(query);
	// More leaves searched best bin first: nearer exact quantisation.
	std::map<int, double> agreement;
	for (int leaves : {1, 2, 4, 8})
	{
		const VocabularyTree tree(vocab, 8, 24, leaves);
		EXPECT_GT(tree.nodes(), 10u);
		const auto fast = tree.quantise(query);
		size_t same = 0;
		for (size_t i = 0; i < exact.size(); i++) same += exact[i] == fast[i];
		agreement[leaves] = double(same) / double(exact.size());
		std::printf("vocabulary tree, %d leaves: %.1f%% of %zu descriptors get the exact nearest word\n", leaves,
					100 * agreement[leaves], exact.size());
	}
	EXPECT_GE(agreement[2], 0.80) << "the default";
	EXPECT_GE(agreement[8], agreement[2]);
	EXPECT_GE(agreement[2], agreement[1]);
}

TEST(VocabularyTree, SmallVocabulariesAreOneExactLeaf)
{
	const Vocabulary vocab(DescriptorMatrix::Random(20, 16), "vdlsd");
	const VocabularyTree tree(vocab, 8, 48);
	EXPECT_EQ(tree.nodes(), 1u);
	const DescriptorMatrix q = DescriptorMatrix::Random(100, 16);
	EXPECT_EQ(tree.quantise(q), vocab.quantise(q));
	EXPECT_THROW(tree.quantise(DescriptorMatrix::Random(3, 8)), std::invalid_argument);
	EXPECT_THROW(VocabularyTree(vocab, 1, 4), std::invalid_argument);
}
