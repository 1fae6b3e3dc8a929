/* Multi-sensor place recognition (placerec). */
#include <mrpt/math/slerp.h>
#include <placerec/core/Trajectory.h>

#include <algorithm>
#include <stdexcept>

namespace placerec
{
void Trajectory::append(double timestamp_s, const mrpt::math::TPose3D& pose)
{
	if (!m_poses.empty() && timestamp_s < m_poses.back().timestamp_s)
		throw std::invalid_argument("trajectory timestamps must not decrease");
	m_poses.push_back({timestamp_s, pose});
}

std::optional<mrpt::math::TPose3D> Trajectory::interpolate(
	double t_s, double max_gap_s) const
{
	// Times within a microsecond of a sample are that sample: the project
	// writes times with six decimals (frames.csv, loops.csv), and a rounded
	// time must still find a trajectory sampled once a frame.
	constexpr double kSameTime_s = 1e-6;
	if (m_poses.empty() || t_s < m_poses.front().timestamp_s - kSameTime_s ||
		t_s > m_poses.back().timestamp_s + kSameTime_s)
		return std::nullopt;
	const auto hi = std::lower_bound(
		m_poses.begin(), m_poses.end(), t_s,
		[](const StampedPose& p, double t) { return p.timestamp_s < t; });
	if (hi != m_poses.end() && hi->timestamp_s - t_s <= kSameTime_s) return hi->pose;
	if (hi != m_poses.begin() && t_s - (hi - 1)->timestamp_s <= kSameTime_s) return (hi - 1)->pose;
	if (hi == m_poses.end() || hi == m_poses.begin()) return std::nullopt;
	const auto lo = hi - 1;
	const double gap = hi->timestamp_s - lo->timestamp_s;
	if (gap > max_gap_s) return std::nullopt;
	const double f = (t_s - lo->timestamp_s) / gap;
	mrpt::math::TPose3D out;
	mrpt::math::slerp(lo->pose, hi->pose, f, out);
	return out;
}

std::optional<mrpt::math::TPose3D> Trajectory::poseNear(double t_s, double max_gap_s) const
{
	if (auto p = interpolate(t_s, max_gap_s)) return p;
	if (m_poses.empty()) return std::nullopt;
	const auto &first = m_poses.front(), &last = m_poses.back();
	if (t_s < first.timestamp_s && first.timestamp_s - t_s <= max_gap_s) return first.pose;
	if (t_s > last.timestamp_s && t_s - last.timestamp_s <= max_gap_s) return last.pose;
	return std::nullopt;
}

}  // namespace placerec
