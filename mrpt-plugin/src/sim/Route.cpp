/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/Route.h>

#include <algorithm>
#include <cmath>

namespace placerec::sim
{
Route::Route(const World& world, double cruise_speed_mps) : m_world(world), m_speed(cruise_speed_mps)
{
	// Block corners in grid units; loops are driven with right-hand
	// traffic. A: blocks (0..2, 0..2) anticlockwise; B: blocks (2..4, 0..2)
	// anticlockwise, whose west side is A's east side driven the other way.
	using C = std::vector<std::array<int, 2>>;
	if (world.profile == Profile::Lighting)
	{
		addLoop("A", "the loop driven once per hour", C{{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});
	}
	else
	{
		addLoop("A", "first loop", C{{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});
		addLoop("connector", "A's first side again, same direction", C{{0, 0}, {2, 0}});
		addLoop("B", "second loop; its west side is A's east side, opposite direction",
				C{{2, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 0}});
		addLoop("A-reversed", "loop A driven the opposite way (reverse revisit)",
				C{{2, 0}, {0, 0}, {0, 2}, {2, 2}, {2, 0}});
		addLoop("B-again", "loop B again, same direction", C{{2, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 0}});
	}
	const double lane = world.profile == Profile::Urban ? 1.8 : 1.5;
	sample(lane, std::min(9.0, world.block_m / 5));
}

void Route::addLoop(const std::string& name, const std::string& note,
					const std::vector<std::array<int, 2>>& corners)
{
	m_legs.push_back({name, note, 0, 0});
	const std::array<double, 2> first{corners[0][0] * m_world.block_m, corners[0][1] * m_world.block_m};
	const bool continues = !m_waypoints.empty() && m_waypoints.back() == first;
	m_leg_marks.push_back(m_waypoints.size() - (continues ? 1 : 0));
	for (const auto& c : corners)
	{
		const std::array<double, 2> p{c[0] * m_world.block_m, c[1] * m_world.block_m};
		if (!m_waypoints.empty() && m_waypoints.back() == p) continue;
		m_waypoints.push_back(p);
	}
}

void Route::sample(double lane_offset_m, double corner_radius_m)
{
	// Lane polyline: each side offset to the right; corners where the
	// offset lines meet.
	const auto& w = m_waypoints;
	std::vector<std::array<double, 2>> lane;
	std::vector<size_t> lane_of_waypoint;
	for (size_t i = 0; i < w.size(); i++)
	{
		auto dirOf = [&](size_t a, size_t b)
		{
			const double dx = w[b][0] - w[a][0], dy = w[b][1] - w[a][1];
			const double n = std::hypot(dx, dy);
			return std::array<double, 2>{dx / n, dy / n};
		};
		const auto din = i > 0 ? dirOf(i - 1, i) : dirOf(i, i + 1);
		const auto dout = i + 1 < w.size() ? dirOf(i, i + 1) : din;
		// Right-hand normals (dy, -dx); the corner is the sum of both offsets
		// for a right angle, the single offset on a straight continuation.
		const std::array<double, 2> nin{din[1], -din[0]}, nout{dout[1], -dout[0]};
		const double dot = din[0] * dout[0] + din[1] * dout[1];
		std::array<double, 2> p = w[i];
		if (dot > 0.5)
			p = {p[0] + nin[0] * lane_offset_m, p[1] + nin[1] * lane_offset_m};
		else
			p = {p[0] + (nin[0] + nout[0]) * lane_offset_m, p[1] + (nin[1] + nout[1]) * lane_offset_m};
		lane_of_waypoint.push_back(lane.size());
		lane.push_back(p);
	}

	// Dense samples every 0.25 m; each corner replaced by a quadratic Bezier
	// from r before it to r after it, so the heading turns smoothly.
	const double step = 0.25;
	m_points.clear();
	auto emitLine = [&](std::array<double, 2> a, std::array<double, 2> b)
	{
		const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
		const int n = std::max(1, int(std::ceil(len / step)));
		for (int k = (m_points.empty() ? 0 : 1); k <= n; k++)
			m_points.push_back({a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n});
	};
	auto toward = [](std::array<double, 2> a, std::array<double, 2> b, double d)
	{
		const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
		const double f = std::min(0.5, d / len);
		return std::array<double, 2>{a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f};
	};
	std::vector<double> corner_at;	// arc length of each corner's apex
	std::array<double, 2> cursor = lane.front();
	for (size_t i = 1; i < lane.size(); i++)
	{
		const bool corner = i + 1 < lane.size();
		if (!corner)
		{
			emitLine(cursor, lane[i]);
			break;
		}
		const auto a = toward(lane[i], lane[i - 1], corner_radius_m);
		const auto b = toward(lane[i], lane[i + 1], corner_radius_m);
		emitLine(cursor, a);
		const int n = 24;
		for (int k = 1; k <= n; k++)
		{
			const double u = double(k) / n;
			const double c0 = (1 - u) * (1 - u), c1 = 2 * u * (1 - u), c2 = u * u;
			m_points.push_back({c0 * a[0] + c1 * lane[i][0] + c2 * b[0], c0 * a[1] + c1 * lane[i][1] + c2 * b[1]});
			if (k == n / 2) corner_at.push_back(double(m_points.size() - 1));
		}
		cursor = b;
	}

	m_cumulative.assign(m_points.size(), 0.0);
	for (size_t k = 1; k < m_points.size(); k++)
		m_cumulative[k] = m_cumulative[k - 1] +
			std::hypot(m_points[k][0] - m_points[k - 1][0], m_points[k][1] - m_points[k - 1][1]);
	for (double& c : corner_at) c = m_cumulative[size_t(c)];

	// Speed: cruising, down to 40% of it at a corner's apex.
	m_time.assign(m_points.size(), 0.0);
	size_t next_corner = 0;
	for (size_t k = 1; k < m_points.size(); k++)
	{
		const double s = m_cumulative[k];
		while (next_corner + 1 < corner_at.size() &&
			   std::abs(corner_at[next_corner + 1] - s) < std::abs(corner_at[next_corner] - s))
			next_corner++;
		const double d = corner_at.empty() ? 1e9 : std::abs(corner_at[next_corner] - s);
		const double v = m_speed * (1 - 0.6 * std::exp(-(d * d) / (2 * 12.0 * 12.0)));
		m_time[k] = m_time[k - 1] + (s - m_cumulative[k - 1]) / v;
	}

	// Leg spans in arc length: from the corner of each leg's first
	// waypoint to the next leg's.
	auto arcOfWaypoint = [&](size_t wi)
	{
		if (wi == 0) return 0.0;
		if (wi + 1 >= w.size()) return length();
		return corner_at[wi - 1];
	};
	for (size_t l = 0; l < m_legs.size(); l++)
	{
		const size_t last = l + 1 < m_legs.size() ? m_leg_marks[l + 1] : w.size() - 1;
		m_legs[l].start_m = arcOfWaypoint(m_leg_marks[l]);
		m_legs[l].end_m = arcOfWaypoint(last);
	}
}

double Route::arcLengthAt(double t_s) const
{
	if (t_s <= 0) return 0;
	if (t_s >= m_time.back()) return m_cumulative.back();
	const size_t k = size_t(std::upper_bound(m_time.begin(), m_time.end(), t_s) - m_time.begin());
	const double f = (t_s - m_time[k - 1]) / (m_time[k] - m_time[k - 1]);
	return m_cumulative[k - 1] + f * (m_cumulative[k] - m_cumulative[k - 1]);
}

size_t Route::sampleAfter(double s) const
{
	const size_t k = size_t(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), s) - m_cumulative.begin());
	return std::clamp<size_t>(k, 1, m_points.size() - 1);
}

mrpt::math::TPose3D Route::poseAt(double t_s) const
{
	const double s = arcLengthAt(t_s);
	const size_t k = sampleAfter(s);
	const double seg = m_cumulative[k] - m_cumulative[k - 1];
	const double f = seg > 0 ? (s - m_cumulative[k - 1]) / seg : 0;
	const double x = m_points[k - 1][0] + f * (m_points[k][0] - m_points[k - 1][0]);
	const double y = m_points[k - 1][1] + f * (m_points[k][1] - m_points[k - 1][1]);
	// Heading from a chord 2 m long centred here: smooth through corners.
	const auto& ahead = m_points[sampleAfter(s + 1.0)];
	const auto& behind = m_points[sampleAfter(s - 1.0)];
	const double yaw = std::atan2(ahead[1] - behind[1], ahead[0] - behind[0]);
	const auto g = m_world.terrain.gradient(x, y);
	const double forward = g[0] * std::cos(yaw) + g[1] * std::sin(yaw);
	const double left = -g[0] * std::sin(yaw) + g[1] * std::cos(yaw);
	// MRPT's pitch turns x towards -z (nose down); roll turns y towards +z.
	return {x, y, m_world.terrain.height(x, y), yaw, -std::atan(forward), std::atan(left)};
}

}  // namespace placerec::sim
