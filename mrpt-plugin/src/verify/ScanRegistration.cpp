/* Multi-sensor place recognition (placerec). */
#include "../core/PointKdTree.h"

#include <placerec/verify/ScanRegistration.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace placerec
{
namespace
{
using KdTree = PointKdTree;

/** Each point's surface normal: the least-spread axis of its neighbours;
 * zero where the neighbourhood is too small or not a surface. */
std::vector<Eigen::Vector3f> normalsOf(const std::vector<Eigen::Vector3f>& pts, const KdTree& tree, int k)
{
	std::vector<Eigen::Vector3f> normals(pts.size(), Eigen::Vector3f::Zero());
	std::vector<size_t> idx(static_cast<size_t>(k));
	std::vector<float> d2(static_cast<size_t>(k));
#pragma omp parallel for schedule(static) firstprivate(idx, d2)
	for (long i = 0; i < long(pts.size()); i++)
	{
		const size_t found = tree.knnSearch(pts[size_t(i)].data(), size_t(k), idx.data(), d2.data());
		if (found < 4) continue;
		Eigen::Vector3f mean = Eigen::Vector3f::Zero();
		for (size_t j = 0; j < found; j++) mean += pts[idx[j]];
		mean /= float(found);
		Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
		for (size_t j = 0; j < found; j++) cov += (pts[idx[j]] - mean) * (pts[idx[j]] - mean).transpose();
		const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
		// A line or a blob has no plane to slide on.
		if (eig.eigenvalues()(1) < 1e-6f || eig.eigenvalues()(0) > 0.3f * eig.eigenvalues()(1)) continue;
		normals[size_t(i)] = eig.eigenvectors().col(0);
	}
	return normals;
}

Eigen::Matrix3d rotationOf(const Eigen::Vector3d& w)
{
	const double a = w.norm();
	if (a < 1e-12) return Eigen::Matrix3d::Identity();
	return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}
}  // namespace

struct PreparedScan::Index
{
	PointCloudView view;
	KdTree tree;
	std::vector<Eigen::Vector3f> normals;
	Index(const std::vector<Eigen::Vector3f>& match, int normal_neighbours)
		: view{match}, tree(3, view, nanoflann::KDTreeSingleIndexAdaptorParams(16))
	{
		tree.buildIndex();
		normals = normalsOf(match, tree, normal_neighbours);
	}
};

PreparedScan::PreparedScan(const std::vector<Eigen::Vector3f>& match, const ScanRegistrationParams& params)
	: m_match(match), m_params(params)
{
	if (match.size() >= 10) m_index = std::make_unique<Index>(match, params.normal_neighbours);
}

PreparedScan::~PreparedScan() = default;

ScanRegistrationResult registerScans(
	const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const Eigen::Isometry3d& initial, const ScanRegistrationParams& p)
{
	return PreparedScan(match, p).align(query, initial);
}

ScanOverlap PreparedScan::overlapAt(const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& T) const
{
	ScanOverlap out;
	if (query.empty() || !m_index) return out;
	const ScanRegistrationParams& p = m_params;
	// Once, not per point (std::tan is not hoisted where errno is kept).
	const double tan_spacing = std::tan(p.structure_spacing_rad);
	size_t close = 0, structure = 0, structure_close = 0;
	for (const auto& qf : query)
	{
		const Eigen::Vector3f qs = (T * qf.cast<double>()).cast<float>();
		size_t j;
		float d2;
		const bool found = m_index->tree.knnSearch(qs.data(), 1, &j, &d2) == 1;
		close += found && d2 <= p.final_distance_m * p.final_distance_m;
		if (qf.z() > p.structure_height_m)
		{
			const double within = std::max(p.final_distance_m, double(qf.norm()) * tan_spacing * 1.5);
			structure++;
			structure_close += found && d2 <= within * within;
		}
	}
	out.overlap = double(close) / double(query.size());
	out.structure_overlap = structure ? double(structure_close) / double(structure) : 0.0;
	return out;
}

ScanRegistrationResult PreparedScan::align(
	const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& initial, int max_iterations,
	int coarse_stride) const
{
	ScanRegistrationResult out;
	out.T_match_query = initial;
	if (query.size() < 10 || !m_index) return out;
	ScanRegistrationParams p = m_params;
	if (max_iterations > 0) p.max_iterations = max_iterations;
	if (coarse_stride > 0) p.coarse_stride = coarse_stride;
	const std::vector<Eigen::Vector3f>& match = m_match;
	const KdTree& tree = m_index->tree;
	const std::vector<Eigen::Vector3f>& normals = m_index->normals;

	Eigen::Isometry3d T = initial;
	for (int it = 0; it < p.max_iterations; it++)
	{
		const double f = p.max_iterations > 1 ? double(it) / double(p.max_iterations - 1) : 1.0;
		const double limit = p.start_distance_m + (p.final_distance_m - p.start_distance_m) * std::min(1.0, 2 * f);
		Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
		Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
		size_t pairs = 0;
		double sum2 = 0;
		const size_t stride = f < 0.5 && query.size() >= 1000 ? size_t(std::max(1, p.coarse_stride)) : 1;
		for (size_t i = 0; i < query.size(); i += stride)
		{
			const Eigen::Vector3d q = T * query[i].cast<double>();
			const Eigen::Vector3f qs = q.cast<float>();
			size_t j;
			float d2;
			if (tree.knnSearch(qs.data(), 1, &j, &d2) != 1 || d2 > limit * limit) continue;
			const Eigen::Vector3d n = normals[j].cast<double>();
			if (n.isZero()) continue;
			const double r = n.dot(q - match[j].cast<double>());
			Eigen::Matrix<double, 6, 1> J;
			J << n, q.cross(n);
			A += J * J.transpose();
			b -= J * r;
			sum2 += r * r;
			pairs++;
		}
		out.iterations = it + 1;
		if (pairs < 6) return out;
		const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
		Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
		step.linear() = rotationOf(x.tail<3>());
		step.translation() = x.head<3>();
		T = step * T;
		out.pairs = pairs;
		out.hessian = A;
		out.rms_m = std::sqrt(sum2 / double(pairs));
		if (f >= 0.5 && x.head<3>().norm() < 1e-4 && x.tail<3>().norm() < 1e-5) break;
	}
	const ScanOverlap o = overlapAt(query, T);
	out.overlap = o.overlap;
	out.structure_overlap = o.structure_overlap;
	out.T_match_query = T;
	out.converged = true;
	return out;
}

}  // namespace placerec
