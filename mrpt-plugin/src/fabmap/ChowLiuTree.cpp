/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/ChowLiuTree.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace placerec
{
namespace
{
/** x log(x / y), with 0 log 0 = 0. */
inline double xlogxy(double x, double y) { return x > 0 ? x * std::log(x / y) : 0.0; }
}  // namespace

double mutualInformation(uint32_t c_i, uint32_t c_j, uint32_t c_ij, uint32_t n)
{
	const double N = n;
	const double pi = c_i / N, pj = c_j / N;
	const double p11 = c_ij / N, p10 = (c_i - c_ij) / N, p01 = (c_j - c_ij) / N;
	const double p00 = 1.0 - p11 - p10 - p01;
	return xlogxy(p11, pi * pj) + xlogxy(p10, pi * (1 - pj)) + xlogxy(p01, (1 - pi) * pj) +
		xlogxy(p00, (1 - pi) * (1 - pj));
}

void ChowLiuTree::validate() const
{
	const size_t V = parent.size();
	if (V == 0) throw std::invalid_argument("Chow-Liu tree has no words");
	if (p_present.size() != V || p_present_given_parent_absent.size() != V ||
		p_present_given_parent_present.size() != V)
		throw std::invalid_argument("Chow-Liu tree arrays disagree in size");
	if (root >= V || parent[root] != kNoParent)
		throw std::invalid_argument("Chow-Liu tree root is invalid");
	// Every word must reach the root without cycles: walk up with a step cap.
	std::vector<uint8_t> state(V, 0);  // 0 unknown, 1 on current path, 2 reaches root
	state[root] = 2;
	for (size_t q = 0; q < V; q++)
	{
		std::vector<size_t> path;
		size_t cur = q;
		while (state[cur] == 0)
		{
			state[cur] = 1;
			path.push_back(cur);
			const int32_t p = parent[cur];
			if (p < 0 || size_t(p) >= V)
				throw std::invalid_argument(
					"Chow-Liu tree: word " + std::to_string(cur) + " has an invalid parent");
			cur = size_t(p);
		}
		if (state[cur] == 1)
			throw std::invalid_argument("Chow-Liu tree: parent links form a cycle at word " + std::to_string(cur));
		for (size_t w : path) state[w] = 2;
	}
	for (size_t q = 0; q < V; q++)
		for (double p : {p_present[q], p_present_given_parent_absent[q], p_present_given_parent_present[q]})
			if (!(p > 0 && p < 1))
				throw std::invalid_argument(
					"Chow-Liu tree: probability of word " + std::to_string(q) + " is not in (0, 1)");
}

void ChowLiuTree::buildChildren()
{
	const size_t V = parent.size();
	child_offsets.assign(V + 1, 0);
	for (size_t q = 0; q < V; q++)
		if (parent[q] >= 0) child_offsets[parent[q] + 1]++;
	for (size_t q = 0; q < V; q++) child_offsets[q + 1] += child_offsets[q];
	child_words.assign(child_offsets[V], 0);
	std::vector<uint32_t> fill(child_offsets.begin(), child_offsets.end() - 1);
	for (size_t q = 0; q < V; q++)
		if (parent[q] >= 0) child_words[fill[parent[q]]++] = uint32_t(q);
}

ChowLiuTree learnChowLiuTree(
	const std::vector<WordIds>& training, uint32_t vocabulary_size, double laplace_alpha)
{
	if (training.empty()) throw std::invalid_argument("Chow-Liu training set is empty");
	if (vocabulary_size == 0) throw std::invalid_argument("vocabulary size is 0");
	const uint32_t V = vocabulary_size;
	const uint32_t N = uint32_t(training.size());

	// Word counts and the inverted index word -> frames (CSR).
	std::vector<uint32_t> count(V, 0);
	for (size_t f = 0; f < training.size(); f++)
	{
		try
		{
			checkAppearanceVector(training[f], V);
		}
		catch (const std::invalid_argument& e)
		{
			throw std::invalid_argument("training frame " + std::to_string(f) + ": " + e.what());
		}
		for (uint32_t w : training[f]) count[w]++;
	}
	std::vector<uint32_t> offsets(V + 1, 0);
	for (uint32_t w = 0; w < V; w++) offsets[w + 1] = offsets[w] + count[w];
	std::vector<uint32_t> frames_of(offsets[V]);
	{
		std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
		for (uint32_t f = 0; f < N; f++)
			for (uint32_t w : training[f]) frames_of[fill[w]++] = f;
	}

	uint32_t root = 0;
	for (uint32_t w = 1; w < V; w++)
		if (count[w] > count[root]) root = w;

	// Prim: best[v] is v's highest mutual information with the tree so far.
	std::vector<double> best(V, -std::numeric_limits<double>::infinity());
	std::vector<int32_t> parent(V, ChowLiuTree::kNoParent);
	std::vector<uint32_t> joint_with_parent(V, 0);
	std::vector<uint8_t> in_tree(V, 0);
	std::vector<uint32_t> co(V, 0), touched;
	touched.reserve(V);

	// Per-word logs, so a pair that never co-occurs (most pairs) costs one
	// log: with p11 = 0, MI = -pi log(1-pj) - pj log(1-pi)
	//                          + p00 (log p00 - log(1-pi) - log(1-pj)).
	std::vector<double> pw(V), log_p(V), log_1p(V);
	for (uint32_t w = 0; w < V; w++)
	{
		pw[w] = double(count[w]) / N;
		log_p[w] = count[w] ? std::log(pw[w]) : 0.0;
		log_1p[w] = count[w] < N ? std::log1p(-pw[w]) : 0.0;
	}
	auto pairMi = [&](uint32_t i, uint32_t j, uint32_t cij) {
		if (count[i] == 0 || count[j] == 0 || count[i] == N || count[j] == N) return 0.0;
		if (cij != 0) return mutualInformation(count[i], count[j], cij, N);
		const double p00 = 1.0 - pw[i] - pw[j];
		const double t00 = p00 > 0 ? p00 * (std::log(p00) - log_1p[i] - log_1p[j]) : 0.0;
		return -pw[i] * log_1p[j] - pw[j] * log_1p[i] + t00;
	};

	uint32_t u = root;
	for (uint32_t step = 0; step < V; step++)
	{
		in_tree[u] = 1;
		// Co-occurrence counts of u with every word, from u's frames.
		for (uint32_t k = offsets[u]; k < offsets[u + 1]; k++)
			for (uint32_t w : training[frames_of[k]])
				if (co[w]++ == 0) touched.push_back(w);

		uint32_t next = V;
		double next_mi = -std::numeric_limits<double>::infinity();
		for (uint32_t v = 0; v < V; v++)
		{
			if (in_tree[v]) continue;
			const double mi = pairMi(u, v, co[v]);
			if (mi > best[v])
			{
				best[v] = mi;
				parent[v] = int32_t(u);
				joint_with_parent[v] = co[v];
			}
			if (best[v] > next_mi)
			{
				next_mi = best[v];
				next = v;
			}
		}
		for (uint32_t w : touched) co[w] = 0;
		touched.clear();
		if (next == V) break;
		u = next;
	}

	ChowLiuTree tree;
	tree.root = root;
	tree.parent = parent;
	tree.training_frames = N;
	tree.p_present.resize(V);
	tree.p_present_given_parent_absent.resize(V);
	tree.p_present_given_parent_present.resize(V);
	const double a = laplace_alpha;
	for (uint32_t q = 0; q < V; q++)
	{
		tree.p_present[q] = (count[q] + a) / (N + 2 * a);
		if (parent[q] < 0)
		{
			tree.p_present_given_parent_absent[q] = tree.p_present[q];
			tree.p_present_given_parent_present[q] = tree.p_present[q];
			continue;
		}
		const uint32_t cp = count[parent[q]], cqp = joint_with_parent[q];
		tree.p_present_given_parent_present[q] = (cqp + a) / (cp + 2 * a);
		tree.p_present_given_parent_absent[q] = (count[q] - cqp + a) / (N - cp + 2 * a);
	}
	tree.buildChildren();
	return tree;
}

}  // namespace placerec
