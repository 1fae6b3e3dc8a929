/* Multi-sensor place recognition (placerec). */
#include "../core/PointKdTree.h"

#include <placerec/features/VdLsdExtractor.h>
#include <placerec/app/CommandLine.h>


#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace placerec
{
namespace
{
using CloudView = PointCloudView;
using KdTree = PointKdTree;

/** nanoflann result set that keeps only the indices, as 32-bit ints. */
struct IndexCollector
{
	float radius_sq;
	std::vector<uint32_t>& out;
	void init() { out.clear(); }
	size_t size() const { return out.size(); }
	bool full() const { return true; }
	bool addPoint(float dist_sq, size_t index)
	{
		if (dist_sq < radius_sq) out.push_back(uint32_t(index));
		return true;
	}
	float worstDist() const { return radius_sq; }
};

/** Indices of the points within `radius` of `q`, in the tree's order:
 * the same scan always gives the same order (the tree is deterministic),
 * and a moved scan the same neighbours, whose sums differ by rounding only,
 * as their coordinates do (sorting them cost 14% of the extractor). */
void radiusSearch(const KdTree& tree, const Eigen::Vector3f& q, float radius, std::vector<uint32_t>& out)
{
	IndexCollector collect{radius * radius, out};
	collect.init();
	tree.radiusSearchCustomCallback(q.data(), collect, nanoflann::SearchParams(32, 0, false));
}

/** All 22 properties of neighbour n seen from point p (class comment). */
void properties(const Eigen::Vector3f& xp, const LocalShape& sp, const Eigen::Vector3f& xn, const LocalShape& sn,
				float radius, float out[22])
{
	const Eigen::Vector3f d = sp.axes.transpose() * (xn - xp) / radius;
	const float u = std::abs(d.x()), v = std::abs(d.y()), w = std::abs(d.z());
	out[0] = u;
	out[1] = v;
	out[2] = w;
	out[3] = std::sqrt(u * u + v * v);
	out[4] = std::sqrt(u * u + w * w);
	out[5] = std::sqrt(v * v + w * w);
	out[6] = std::sqrt(u * u + v * v + w * w);
	const Eigen::Matrix3f r = sp.axes.transpose() * sn.axes;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) out[7 + 3 * i + j] = std::abs(r(i, j));
	const Eigen::Vector3f l = sn.eigenvalues;
	const float sum = l.sum();
	out[16] = l[0] / sum;
	out[17] = l[1] / sum;
	out[18] = l[2] / sum;
	out[19] = l[0] > 0 ? l[1] / l[0] : 0.f;
	out[20] = l[0] > 0 ? l[2] / l[0] : 0.f;
	out[21] = l[1] > 0 ? l[2] / l[1] : 0.f;
}
}  // namespace

const std::vector<std::string>& VdLsdExtractor::propertyNames()
{
	static const std::vector<std::string> names = {
		"pos_x",  "pos_y",	"pos_z",   "pos_xy",  "pos_xz",	 "pos_yz",	   "pos_xyz",	 "rot_11",
		"rot_12", "rot_13", "rot_21",  "rot_22",  "rot_23",	 "rot_31",	   "rot_32",	 "rot_33",
		"disp_l1", "disp_l2", "disp_l3", "disp_l2_l1", "disp_l3_l1", "disp_l3_l2"};
	return names;
}

VdLsdExtractor::HistogramLayout VdLsdExtractor::layoutOf(const std::string& properties, int bins)
{
	HistogramLayout layout;
	layout.bins = bins;
	const auto& names = propertyNames();
	for (const auto& p : splitList(properties))
	{
		const auto it = std::find(names.begin(), names.end(), p);
		if (it == names.end())
		{
			std::string valid;
			for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
			throw std::invalid_argument("unknown VD-LSD property '" + p + "'; valid properties: " + valid);
		}
		layout.properties.push_back(int(it - names.begin()));
	}
	if (layout.properties.empty()) throw std::invalid_argument("VD-LSD needs at least one property");
	const double length = std::pow(double(bins), double(layout.properties.size()));
	if (length > double(1 << 20)) throw std::invalid_argument("VD-LSD descriptor longer than 2^20 bins");
	layout.length = size_t(length);
	return layout;
}

size_t VdLsdExtractor::HistogramLayout::binOf(const float props[22]) const
{
	size_t bin = 0;
	for (size_t m = properties.size(); m-- > 0;)
	{
		const int b = std::min(bins - 1, int(props[properties[m]] * float(bins)));
		bin = bin * size_t(bins) + size_t(std::max(0, b));
	}
	return bin;
}

VdLsdExtractor::VdLsdExtractor(const VdLsdOptions& options)
	: m_options(options), m_words(layoutOf(options.properties, options.bins))
{
	if (!splitList(options.verification_properties).empty())
	{
		HistogramLayout v = layoutOf(options.verification_properties, options.verification_bins);
		if (v.properties != m_words.properties || v.bins != m_words.bins) m_verification = std::move(v);
	}
}

std::vector<Eigen::Vector3f> voxelThin(const std::vector<Eigen::Vector3f>& points, double voxel_size_m)
{
	if (voxel_size_m <= 0) return points;
	struct Cell
	{
		Eigen::Vector3d sum = Eigen::Vector3d::Zero();
		uint32_t n = 0;
		uint32_t order = 0;
	};
	std::unordered_map<uint64_t, Cell> cells;
	cells.reserve(points.size());
	const double inv = 1.0 / voxel_size_m;
	for (const auto& p : points)
	{
		// 21 bits a coordinate: +-10 km at 1 cm voxels.
		auto key = [&](float c) { return uint64_t(int64_t(std::floor(c * inv)) + (1 << 20)) & 0x1FFFFF; };
		const uint64_t k = key(p.x()) | key(p.y()) << 21 | key(p.z()) << 42;
		auto [it, fresh] = cells.try_emplace(k);
		if (fresh) it->second.order = uint32_t(cells.size() - 1);
		it->second.sum += p.cast<double>();
		it->second.n++;
	}
	// Output in order of first appearance, so the result is deterministic.
	std::vector<Eigen::Vector3f> out(cells.size());
	for (const auto& [k, c] : cells) out[c.order] = (c.sum / c.n).cast<float>();
	return out;
}

VdLsdFeatures VdLsdExtractor::extract(const std::vector<Eigen::Vector3f>& input, VdLsdDescriptors wanted) const
{
	VdLsdFeatures f;
	std::vector<Eigen::Vector3f> finite;
	finite.reserve(input.size());
	for (const auto& p : input)
		if (p.allFinite()) finite.push_back(p);
	const std::vector<Eigen::Vector3f> pts = voxelThin(finite, m_options.voxel_size_m);
	f.descriptors.resize(0, Eigen::Index(m_words.length));
	if (pts.empty()) return f;

	const CloudView view{pts};
	KdTree tree(3, view, nanoflann::KDTreeSingleIndexAdaptorParams(32));
	tree.buildIndex();
	const float shape_radius = float(m_options.shape_radius_m);
	const float radius = float(m_options.support_radius_m);

	// The local shape of every point (neighbours need theirs too), on all
	// cores; unoriented: only salient points need the sign rule. When the
	// suppression radius is the shape radius, the neighbour lists are kept
	// for it instead of searching twice.
	const bool keep_lists = m_options.nms_radius_m == m_options.shape_radius_m;
	std::vector<LocalShape> shapes(pts.size());
	std::vector<std::vector<uint32_t>> lists(keep_lists ? pts.size() : 0);
#pragma omp parallel
	{
		std::vector<uint32_t> nb_t;
#pragma omp for schedule(dynamic, 256)
		for (size_t i = 0; i < pts.size(); i++)
		{
			radiusSearch(tree, pts[i], shape_radius, nb_t);
			shapes[i] = localShapeOf(pts, nb_t, size_t(m_options.min_neighbours), false);
			if (keep_lists) lists[i] = nb_t;
		}
	}
	// Salient candidates, then non-maximum suppression (ties: lower index),
	// on all cores.
	std::vector<uint8_t> is_max(pts.size(), 0);
	const float nms_radius = float(m_options.nms_radius_m);
#pragma omp parallel
	{
		std::vector<uint32_t> nb_t;
#pragma omp for schedule(dynamic, 256)
		for (size_t i = 0; i < pts.size(); i++)
		{
			if (!shapes[i].valid || shapes[i].saliency() < m_options.min_saliency) continue;
			bool best = true;
			if (nms_radius > 0)
			{
				if (!keep_lists) radiusSearch(tree, pts[i], nms_radius, nb_t);
				const std::vector<uint32_t>& around = keep_lists ? lists[i] : nb_t;
				const float si = shapes[i].saliency();
				for (uint32_t j : around)
				{
					if (j == i || !shapes[j].valid) continue;
					const float sj = shapes[j].saliency();
					if (sj > si || (sj == si && j < i))
					{
						best = false;
						break;
					}
				}
			}
			is_max[i] = best;
		}
	}
	std::vector<uint32_t> kept;
	for (size_t i = 0; i < pts.size(); i++)
		if (is_max[i]) kept.push_back(uint32_t(i));
	std::stable_sort(kept.begin(), kept.end(), [&](uint32_t a, uint32_t b) {
		return shapes[a].saliency() > shapes[b].saliency();
	});
	if (kept.size() > size_t(m_options.max_points)) kept.resize(size_t(m_options.max_points));

	// Descriptors: the joint histograms of the chosen properties, both
	// from one pass over each point's support.
	const HistogramLayout* verification =
		wanted == VdLsdDescriptors::WordsAndVerification && m_verification ? &*m_verification : nullptr;
	f.descriptors.setZero(Eigen::Index(kept.size()), Eigen::Index(m_words.length));
	if (verification) f.verification_descriptors.setZero(Eigen::Index(kept.size()), Eigen::Index(verification->length));
	// The saliency ranking above used the shape radius; the descriptor's own
	// frame comes from its support, oriented by the sign rule.
	const bool support_is_shape = keep_lists && m_options.support_radius_m == m_options.shape_radius_m;
	f.positions.resize(kept.size());
	f.shapes.resize(kept.size());
	f.saliency.resize(kept.size());
	auto normalise = [](auto&& row, float total, size_t length)
	{
		if (total > 0)
			row /= total;
		else
			row.setConstant(1.f / float(length));
	};
#pragma omp parallel
	{
		std::vector<uint32_t> nb_t;
		float props[22];
#pragma omp for schedule(dynamic, 8)
	for (size_t k = 0; k < kept.size(); k++)
	{
		const uint32_t i = kept[k];
		if (!support_is_shape) radiusSearch(tree, pts[i], radius, nb_t);
		const std::vector<uint32_t>& around = support_is_shape ? lists[i] : nb_t;
		const float saliency = shapes[i].saliency();
		const LocalShape own = localShapeOf(pts, around, size_t(m_options.min_neighbours), true);	// oriented
		f.positions[k] = pts[i];
		f.shapes[k] = own;
		f.saliency[k] = saliency;
		float total = 0;
		for (uint32_t j : around)
		{
			if (j == i || !shapes[j].valid) continue;
			properties(pts[i], own, pts[j], shapes[j], radius, props);
			f.descriptors(Eigen::Index(k), Eigen::Index(m_words.binOf(props))) += 1.f;
			if (verification)
				f.verification_descriptors(Eigen::Index(k), Eigen::Index(verification->binOf(props))) += 1.f;
			total += 1.f;
		}
		normalise(f.descriptors.row(Eigen::Index(k)), total, m_words.length);
		if (verification)
			normalise(f.verification_descriptors.row(Eigen::Index(k)), total, verification->length);
	}
	}
	return f;
}

}  // namespace placerec
