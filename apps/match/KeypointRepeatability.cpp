/* Multi-sensor place recognition (placerec). */
#include "KeypointRepeatability.h"

namespace placerec
{
KeypointRepeatability keypointRepeatability(
	const LocatedFeatures& query, const LocatedFeatures& match, const std::vector<std::pair<size_t, size_t>>& matches,
	const Eigen::Isometry3d& T_match_query_truth, double tolerance_m)
{
	KeypointRepeatability r;
	r.matches = matches.size();
	const float tolerance = float(tolerance_m);
	std::vector<long> matched_to(query.size(), -1);
	for (const auto& [q, m] : matches) matched_to[q] = long(m);
	for (size_t i = 0; i < query.size(); i++)
	{
		const Eigen::Vector3f p = (T_match_query_truth * query.positions[i].cast<double>()).cast<float>();
		auto same = [&](size_t j) { return (match.positions[j] - p).norm() < tolerance; };
		if (matched_to[i] >= 0 && same(size_t(matched_to[i]))) r.matches_true++;
		bool shared = false;
		for (size_t j = 0; j < match.size() && !shared; j++) shared = same(j);
		if (!shared) continue;
		r.repeated++;
		Eigen::Index nearest = 0;
		(match.descriptors.rowwise() - query.descriptors.row(Eigen::Index(i))).rowwise().squaredNorm().minCoeff(&nearest);
		if (same(size_t(nearest))) r.nearest_is_same++;
		if (matched_to[i] >= 0) r.matched++;
	}
	return r;
}

}  // namespace placerec
