/* Multi-sensor place recognition (placerec). */
#include "MatchesAtPose.h"

#include "PinholeProjection.h"

#include <placerec/core/NearestTwo.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace placerec
{
namespace
{
/** The query's keypoints by square cells of the image, for the search. */
class KeypointGrid
{
   public:
	KeypointGrid(const LocatedFeatures& features, double cell_px) : m_cell(cell_px)
	{
		for (size_t i = 0; i < features.keypointCount(); i++)
		{
			const Eigen::Vector2f& p = features.keypointPixel(i);
			if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6f) continue;
			m_cells[key(cellOf(p.x()), cellOf(p.y()))].push_back(i);
		}
	}

	/** Calls f(i) for every keypoint in the cells a disc touches. */
	template <class F>
	void forEachNear(const Eigen::Vector2d& centre, double radius, F&& f) const
	{
		const long x0 = cellOf(centre.x() - radius), x1 = cellOf(centre.x() + radius);
		const long y0 = cellOf(centre.y() - radius), y1 = cellOf(centre.y() + radius);
		for (long y = y0; y <= y1; y++)
			for (long x = x0; x <= x1; x++)
			{
				const auto it = m_cells.find(key(x, y));
				if (it == m_cells.end()) continue;
				for (size_t i : it->second) f(i);
			}
	}

   private:
	long cellOf(double v) const { return long(std::floor(v / m_cell)); }
	static uint64_t key(long x, long y) { return (uint64_t(uint32_t(x)) << 32) | uint64_t(uint32_t(y)); }

	double m_cell;
	std::unordered_map<uint64_t, std::vector<size_t>> m_cells;
};

constexpr double kChi2TwoDof99 = 9.21;
}  // namespace

std::vector<std::pair<size_t, size_t>> matchesAtPose(
	const LocatedFeatures& query, const LocatedFeatures& match, const Eigen::Isometry3d& T_match_query,
	const VerificationOptions& o)
{
	std::vector<std::pair<size_t, size_t>> out;
	if (!query.camera || query.pixels.size() != query.size() || query.keypointCount() == 0 || match.size() == 0 ||
		match.descriptors.cols() != query.descriptors.cols())
		return out;
	const PinholeCamera& cam = *query.camera;
	const Eigen::Isometry3d T_vehicle_camera(cam.T_vehicle_camera);
	const Eigen::Isometry3d T_camera_match = (T_match_query * T_vehicle_camera).inverse();
	const bool match_uncertain = match.covariances.size() == match.size();
	const double window2 = o.guided_window_px * o.guided_window_px;
	// Gates wider than this are not searched: a point whose projection is
	// that uncertain says nothing of where it is.
	const double max_radius = 10 * o.guided_window_px;
	const KeypointGrid grid(query, std::max(8.0, o.guided_window_px));
	// Every query keypoint's descriptor as floats, located ones first.
	const size_t located = query.size();
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> descriptors(
		Eigen::Index(query.keypointCount()), query.descriptors.cols());
	if (located > 0) descriptors.topRows(Eigen::Index(located)) = query.descriptors;
	if (query.image_only_descriptors.rows() > 0)
	{
		if (query.image_only_descriptors.cols() != query.descriptors.cols() ||
			size_t(query.image_only_descriptors.rows()) != query.image_only_pixels.size())
			return out;
		descriptors.bottomRows(query.image_only_descriptors.rows()) = query.image_only_descriptors.cast<float>();
	}
	const Eigen::VectorXf query_norms = descriptors.rowwise().norm();
	const Eigen::VectorXf match_norms = match.descriptors.rowwise().norm();
	const float ratio2 = float(o.guided_ratio * o.guided_ratio);

	// For each query keypoint: its nearest match point so far and the distance.
	std::vector<std::pair<size_t, float>> best_for_query(
		query.keypointCount(), {0, std::numeric_limits<float>::infinity()});
	for (size_t j = 0; j < match.size(); j++)
	{
		const Eigen::Vector3d c = T_camera_match * match.positions[j].cast<double>();
		if (c.z() < 0.1) continue;
		const Eigen::Vector2d p = pixelOf(cam, c);
		if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6) continue;
		Eigen::Matrix2d S = (cam.pixel_sigma_px * cam.pixel_sigma_px + window2 / kChi2TwoDof99) * Eigen::Matrix2d::Identity();
		if (match_uncertain)
		{
			const Eigen::Matrix<double, 2, 3> Jp = projectionJacobian(cam, c);
			const Eigen::Matrix3d R = T_camera_match.linear();
			S += Jp * R * match.covariances[j].cast<double>() * R.transpose() * Jp.transpose();
		}
		const double radius = std::sqrt(kChi2TwoDof99 * Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues()(1));
		if (!(radius <= max_radius)) continue;
		const Eigen::Matrix2d S_inv = S.inverse();
		NearestTwo nearest;
		grid.forEachNear(p, radius, [&](size_t i) {
			const Eigen::Vector2d r = query.keypointPixel(i).cast<double>() - p;
			if (r.dot(S_inv * r) >= kChi2TwoDof99) return;
			nearest.offer((descriptors.row(Eigen::Index(i)) - match.descriptors.row(Eigen::Index(j))).norm(), i);
		});
		const float best = nearest.best;
		if (!nearest.found() || !(best * best < ratio2 * nearest.second * nearest.second)) continue;
		const size_t arg = nearest.arg;
		const float scale = 0.5f * (query_norms(Eigen::Index(arg)) + match_norms(Eigen::Index(j)));
		if (!(best <= float(o.guided_max_distance) * scale)) continue;
		if (best < best_for_query[arg].second) best_for_query[arg] = {j, best};
	}
	for (size_t i = 0; i < query.keypointCount(); i++)
		if (std::isfinite(best_for_query[i].second)) out.emplace_back(i, best_for_query[i].first);
	return out;
}

std::vector<std::pair<size_t, size_t>> withNewPairs(
	std::vector<std::pair<size_t, size_t>> pairs, const std::vector<std::pair<size_t, size_t>>& more)
{
	size_t query_end = 0, match_end = 0;
	auto reach = [&](const std::vector<std::pair<size_t, size_t>>& set) {
		for (const auto& [i, j] : set)
		{
			query_end = std::max(query_end, i + 1);
			match_end = std::max(match_end, j + 1);
		}
	};
	reach(pairs);
	reach(more);
	std::vector<char> query_used(query_end, 0), match_used(match_end, 0);
	for (const auto& [i, j] : pairs) query_used[i] = match_used[j] = 1;
	for (const auto& [i, j] : more)
	{
		if (query_used[i] || match_used[j]) continue;
		query_used[i] = match_used[j] = 1;
		pairs.emplace_back(i, j);
	}
	return pairs;
}

}  // namespace placerec
