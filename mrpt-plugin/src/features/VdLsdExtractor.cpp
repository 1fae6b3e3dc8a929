/* Multi-sensor place recognition (placerec). */
#include "../core/CellIds.h"
#include "../core/PointGrid.h"

#include <placerec/features/VdLsdExtractor.h>
#include <placerec/app/CommandLine.h>


#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace placerec
{
namespace
{
/** Property indices (propertyNames()) by the work they take: the three
 * absolute offsets come with every pair, the rest only when a layout
 * reads them. */
constexpr uint32_t kOffsetNorms = 0xFu << 3;	   // pos_xy .. pos_xyz: square roots
constexpr uint32_t kRotations = 0x1FFu << 7;	   // rot_11 .. rot_33: a 3x3 product

/** Properties 16 - 21 of a neighbour depend on its own shape alone: made
 * once a point, not once a pair. */
std::array<float, 6> dispersionOf(const LocalShape& s)
{
	const Eigen::Vector3f l = s.eigenvalues;
	const float sum = l.sum();
	return {l[0] / sum,
			l[1] / sum,
			l[2] / sum,
			l[0] > 0 ? l[1] / l[0] : 0.f,
			l[0] > 0 ? l[2] / l[0] : 0.f,
			l[1] > 0 ? l[2] / l[1] : 0.f};
}

/** The properties of neighbour n seen from point p (class comment) that
 * `needed` asks for (bits by index); the others are left as they were. */
void properties(const Eigen::Vector3f& xp, const LocalShape& sp, const Eigen::Vector3f& xn, const LocalShape& sn,
				const std::array<float, 6>& dispersion_n, float radius, uint32_t needed, float out[22])
{
	const Eigen::Vector3f d = sp.axes.transpose() * (xn - xp) / radius;
	const float u = std::abs(d.x()), v = std::abs(d.y()), w = std::abs(d.z());
	out[0] = u;
	out[1] = v;
	out[2] = w;
	if (needed & kOffsetNorms)
	{
		out[3] = std::sqrt(u * u + v * v);
		out[4] = std::sqrt(u * u + w * w);
		out[5] = std::sqrt(v * v + w * w);
		out[6] = std::sqrt(u * u + v * v + w * w);
	}
	if (needed & kRotations)
	{
		const Eigen::Matrix3f r = sp.axes.transpose() * sn.axes;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) out[7 + 3 * i + j] = std::abs(r(i, j));
	}
	std::copy(dispersion_n.begin(), dispersion_n.end(), out + 16);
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
	// Cells numbered in order of first appearance, each point's sum in
	// point order: the result is deterministic.
	CellIds ids(points.size() / 2);
	std::vector<Eigen::Vector3d> sums;
	std::vector<uint32_t> counts;
	const double inv = 1.0 / voxel_size_m;
	for (const auto& p : points)
	{
		const uint32_t c = ids.insert(cellKeyOf(p.x(), p.y(), p.z(), inv));
		if (c == sums.size())
		{
			sums.emplace_back(Eigen::Vector3d::Zero());
			counts.push_back(0);
		}
		sums[c] += p.cast<double>();
		counts[c]++;
	}
	std::vector<Eigen::Vector3f> out(sums.size());
	for (size_t c = 0; c < sums.size(); c++) out[c] = (sums[c] / counts[c]).cast<float>();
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

	const float shape_radius = float(m_options.shape_radius_m);
	const float radius = float(m_options.support_radius_m);
	// Cells a little larger than the shape radius: a cell's neighbours
	// within it lie in the 27 cells around it, whatever the rounding.
	const PointGrid grid(pts, double(shape_radius) * (1 + 1e-6));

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
#pragma omp for schedule(dynamic, 32)
		for (size_t c = 0; c < grid.cells(); c++)
			grid.visitNeighboursOfCell(c, shape_radius, nb_t, [&](uint32_t i, const std::vector<uint32_t>& around) {
				shapes[i] = localShapeOf(pts, around, size_t(m_options.min_neighbours), false);
				if (keep_lists) lists[i] = around;
			});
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
				if (!keep_lists) grid.within(pts[i], nms_radius, nb_t);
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
	uint32_t needed = 0;
	for (const HistogramLayout* layout : {&m_words, verification})
		if (layout)
			for (int p : layout->properties) needed |= 1u << p;
	std::vector<std::array<float, 6>> dispersion(pts.size());
	for (size_t i = 0; i < pts.size(); i++)
		if (shapes[i].valid) dispersion[i] = dispersionOf(shapes[i]);
#pragma omp parallel
	{
		std::vector<uint32_t> nb_t;
		float props[22] = {};
#pragma omp for schedule(dynamic, 8)
	for (size_t k = 0; k < kept.size(); k++)
	{
		const uint32_t i = kept[k];
		if (!support_is_shape) grid.within(pts[i], radius, nb_t);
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
			properties(pts[i], own, pts[j], shapes[j], dispersion[j], radius, needed, props);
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
