/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/fabmap/ChowLiuTree.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

using namespace placerec;

namespace
{
using Edge = std::pair<uint32_t, uint32_t>;

std::set<Edge> edgesOf(const std::vector<int32_t>& parent)
{
	std::set<Edge> e;
	for (uint32_t q = 0; q < parent.size(); q++)
		if (parent[q] >= 0) e.insert({std::min<uint32_t>(q, parent[q]), std::max<uint32_t>(q, parent[q])});
	return e;
}

/** Oracle: Kruskal over every pair's mutual information. */
std::pair<std::set<Edge>, double> bruteForceMaximumSpanningTree(const std::vector<WordIds>& data, uint32_t V)
{
	const uint32_t N = uint32_t(data.size());
	std::vector<std::vector<uint32_t>> c(V, std::vector<uint32_t>(V, 0));
	for (const auto& z : data)
		for (uint32_t a : z)
			for (uint32_t b : z) c[a][b]++;
	std::vector<std::tuple<double, uint32_t, uint32_t>> edges;
	for (uint32_t i = 0; i < V; i++)
		for (uint32_t j = i + 1; j < V; j++) edges.emplace_back(mutualInformation(c[i][i], c[j][j], c[i][j], N), i, j);
	std::sort(edges.rbegin(), edges.rend());
	std::vector<uint32_t> comp(V);
	std::iota(comp.begin(), comp.end(), 0);
	std::function<uint32_t(uint32_t)> find = [&](uint32_t x) { return comp[x] == x ? x : comp[x] = find(comp[x]); };
	std::set<Edge> tree;
	double weight = 0;
	for (const auto& [mi, i, j] : edges)
		if (find(i) != find(j))
		{
			comp[find(i)] = find(j);
			tree.insert({i, j});
			weight += mi;
		}
	return {tree, weight};
}

double treeWeight(const std::vector<WordIds>& data, uint32_t V, const std::set<Edge>& tree)
{
	const uint32_t N = uint32_t(data.size());
	std::vector<std::vector<uint32_t>> c(V, std::vector<uint32_t>(V, 0));
	for (const auto& z : data)
		for (uint32_t a : z)
			for (uint32_t b : z) c[a][b]++;
	double w = 0;
	for (const auto& [i, j] : tree) w += mutualInformation(c[i][i], c[j][j], c[i][j], N);
	return w;
}

/** Samples frames from a known tree: root present with 0.5, each child
 * present with 0.9 when its parent is, 0.05 when it is not. */
std::vector<WordIds> sampleFromTree(const std::vector<int32_t>& parent, size_t n, std::mt19937_64& rng)
{
	std::bernoulli_distribution root(0.5), on(0.9), off(0.05);
	std::vector<WordIds> out;
	for (size_t f = 0; f < n; f++)
	{
		std::vector<uint8_t> z(parent.size());
		for (size_t q = 0; q < parent.size(); q++)  // parents precede children
			z[q] = parent[q] < 0 ? root(rng) : (z[parent[q]] ? on(rng) : off(rng));
		WordIds ids;
		for (uint32_t q = 0; q < z.size(); q++)
			if (z[q]) ids.push_back(q);
		out.push_back(ids);
	}
	return out;
}
}  // namespace

TEST(ChowLiuTree, MutualInformationOfIndependentAndIdenticalWords)
{
	EXPECT_NEAR(mutualInformation(50, 50, 25, 100), 0.0, 1e-12);  // independent
	EXPECT_NEAR(mutualInformation(50, 50, 50, 100), std::log(2.0), 1e-12);	// identical
	EXPECT_GT(mutualInformation(10, 10, 0, 100), 0.0) << "never together is information too";
}

TEST(ChowLiuTree, EqualsTheBruteForceMaximumSpanningTree)
{
	std::mt19937_64 rng(3);
	const uint32_t V = 14;
	// Correlated sparse data: a few latent causes switch groups of words.
	std::vector<WordIds> data;
	std::bernoulli_distribution cause(0.3), noise(0.04), follow(0.7);
	for (int f = 0; f < 400; f++)
	{
		WordIds z;
		const bool c1 = cause(rng), c2 = cause(rng);
		for (uint32_t q = 0; q < V; q++)
			if ((q < 5 && c1 && follow(rng)) || (q >= 5 && q < 9 && c2 && follow(rng)) || noise(rng)) z.push_back(q);
		data.push_back(z);
	}
	const ChowLiuTree tree = learnChowLiuTree(data, V);
	tree.validate();
	const auto [oracle, oracle_weight] = bruteForceMaximumSpanningTree(data, V);
	EXPECT_NEAR(treeWeight(data, V, edgesOf(tree.parent)), oracle_weight, 1e-12);
	EXPECT_EQ(edgesOf(tree.parent), oracle);
}

TEST(ChowLiuTree, RecoversTheTreeDataWasSampledFrom)
{
	std::mt19937_64 rng(11);
	const uint32_t V = 25;
	std::vector<int32_t> truth(V, ChowLiuTree::kNoParent);
	for (uint32_t q = 1; q < V; q++) truth[q] = int32_t(std::uniform_int_distribution<uint32_t>(0, q - 1)(rng));
	const auto data = sampleFromTree(truth, 20000, rng);
	const ChowLiuTree tree = learnChowLiuTree(data, V);
	EXPECT_EQ(edgesOf(tree.parent), edgesOf(truth));
	// The learnt conditionals are the sampling ones.
	for (uint32_t q = 0; q < V; q++)
	{
		if (tree.parent[q] < 0) continue;
		const bool same_direction = truth[q] == tree.parent[q];
		if (!same_direction) continue;
		EXPECT_NEAR(tree.p_present_given_parent_present[q], 0.9, 0.03);
		EXPECT_NEAR(tree.p_present_given_parent_absent[q], 0.05, 0.02);
	}
}

TEST(ChowLiuTree, ChildrenListsAndValidation)
{
	std::mt19937_64 rng(5);
	std::vector<int32_t> truth = {-1, 0, 0, 1, 1, 2};
	const ChowLiuTree tree = learnChowLiuTree(sampleFromTree(truth, 3000, rng), 6);
	size_t children = 0;
	for (uint32_t q = 0; q < 6; q++)
		for (uint32_t k = tree.child_offsets[q]; k < tree.child_offsets[q + 1]; k++)
		{
			EXPECT_EQ(tree.parent[tree.child_words[k]], int32_t(q));
			children++;
		}
	EXPECT_EQ(children, 5u);

	ChowLiuTree cyclic = tree;
	cyclic.parent[tree.root == 0 ? 1 : 0] = int32_t(tree.root == 0 ? 1 : 0);
	EXPECT_THROW(cyclic.validate(), std::invalid_argument);
	ChowLiuTree short_arrays = tree;
	short_arrays.p_present.pop_back();
	EXPECT_THROW(short_arrays.validate(), std::invalid_argument);
}

TEST(ChowLiuTree, BadTrainingDataIsAnError)
{
	EXPECT_THROW(learnChowLiuTree({}, 10), std::invalid_argument);
	EXPECT_THROW(learnChowLiuTree({{1, 2}}, 0), std::invalid_argument);
	try
	{
		learnChowLiuTree({{1, 2}, {3, 10}}, 10);
		FAIL();
	}
	catch (const std::invalid_argument& e)
	{
		EXPECT_NE(std::string(e.what()).find("training frame 1"), std::string::npos) << e.what();
		EXPECT_NE(std::string(e.what()).find("word id 10"), std::string::npos) << e.what();
	}
}
