/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/Route.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace placerec::sim
{
namespace
{
using Point2 = std::array<double, 2>;

std::vector<double> cumulativeLength(const std::vector<Point2>& points)
{
	std::vector<double> c(points.size(), 0.0);
	for (size_t k = 1; k < points.size(); k++)
		c[k] = c[k - 1] + std::hypot(points[k][0] - points[k - 1][0], points[k][1] - points[k - 1][1]);
	return c;
}

/** The path resampled every step metres of its length, then averaged four
 * times over +-half_width_m (narrower near the ends, which stay where they
 * are). A moving average keeps an evenly sampled straight line as it is and
 * turns a kink into a curve of continuous heading several half widths long;
 * wider averages cut corners towards the kerb (1 m keeps rural lanes at
 * least 0.5 m from the road's edge, 3 m did not). */
std::vector<Point2> smoothedPath(const std::vector<Point2>& raw, const std::vector<double>& cumulative, double step,
								 double half_width_m)
{
	const double length = cumulative.back();
	const size_t n = size_t(std::ceil(length / step)) + 1;
	std::vector<Point2> even(n);
	for (size_t i = 0, k = 1; i < n; i++)
	{
		const double s = std::min(length, double(i) * step);
		while (k + 1 < raw.size() && cumulative[k] < s) k++;
		const double seg = cumulative[k] - cumulative[k - 1];
		const double f = seg > 0 ? std::clamp((s - cumulative[k - 1]) / seg, 0.0, 1.0) : 0;
		even[i] = {raw[k - 1][0] + f * (raw[k][0] - raw[k - 1][0]), raw[k - 1][1] + f * (raw[k][1] - raw[k - 1][1])};
	}
	const size_t w = size_t(std::lround(half_width_m / step));
	for (int pass = 0; pass < 4; pass++)
	{
		std::vector<Point2> sum(n + 1, Point2{0, 0});
		for (size_t i = 0; i < n; i++) sum[i + 1] = {sum[i][0] + even[i][0], sum[i][1] + even[i][1]};
		std::vector<Point2> out(n);
		for (size_t i = 0; i < n; i++)
		{
			const size_t h = std::min({w, i, n - 1 - i});
			const double m = double(2 * h + 1);
			out[i] = {(sum[i + h + 1][0] - sum[i - h][0]) / m, (sum[i + h + 1][1] - sum[i - h][1]) / m};
		}
		even = std::move(out);
	}
	return even;
}
}  // namespace

Route::Route(const World& world, double cruise_speed_mps)
	: m_world(world), m_speed(cruise_speed_mps),
	  m_plan(planRoute(world.network, world.profile, world.seed, world.route_length_m))
{
	for (DirectedStreet d : m_plan.steps)
	{
		const auto line = world.network.polyline(d);
		m_step_marks.push_back(m_waypoints.empty() ? 0 : m_waypoints.size() - 1);
		for (size_t i = m_waypoints.empty() ? 0 : 1; i < line.size(); i++) m_waypoints.push_back(line[i]);
	}
	if (m_waypoints.size() < 2)
		throw std::runtime_error(std::string("the ") + profileName(world.profile) + " world of seed " +
								 std::to_string(world.seed) + " has no drivable route");
	sample(laneOffset(world.profile), 8.0);
}

void Route::sample(double lane_offset_m, double corner_radius_m)
{
	// Lane polyline: each side offset to the right; corners where the
	// offset lines meet.
	const auto& w = m_waypoints;
	std::vector<std::array<double, 2>> lane;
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
		// Right-hand normals (dy, -dx); the corner is where both offset lines
		// meet (the mitre), capped for the sharpest turns.
		const std::array<double, 2> nin{din[1], -din[0]}, nout{dout[1], -dout[0]};
		const double dot = din[0] * dout[0] + din[1] * dout[1];
		const double mitre = dot > -0.8 ? std::min(3.0, 1 / std::sqrt((1 + dot) / 2)) : 1.0;
		std::array<double, 2> m = dot > -0.8 ? std::array<double, 2>{nin[0] + nout[0], nin[1] + nout[1]} : nin;
		const double mn = std::hypot(m[0], m[1]);
		std::array<double, 2> p = {w[i][0] + m[0] / mn * mitre * lane_offset_m, w[i][1] + m[1] / mn * mitre * lane_offset_m};
		lane.push_back(p);
	}

	// Dense samples every 0.25 m; each corner replaced by a quadratic Bezier
	// from r before it to r after it, so the heading turns smoothly.
	const double step = 0.25;
	m_points.clear();
	auto emitLine = [&](std::array<double, 2> a, std::array<double, 2> b)
	{
		const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
		if (len < 1e-6 && !m_points.empty()) return;  // corners that meet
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

	// Corners on short or bowed streets leave kinks the Bezier cannot round
	// (its legs are at most half a segment): resampled evenly and smoothed,
	// the path keeps its straights and turns without kinks.
	const std::vector<double> raw_cumulative = cumulativeLength(m_points);
	for (double& c : corner_at) c = raw_cumulative[size_t(c)];
	m_points = smoothedPath(m_points, raw_cumulative, step, 1.0);
	m_cumulative = cumulativeLength(m_points);
	for (double& c : corner_at)
		c = m_cumulative[std::min(m_points.size() - 1, size_t(std::lround(c / step)))];

	// The tangent at each sample from its neighbours, unwrapped, so the
	// heading between two samples is interpolated along the turn: the
	// vehicle points where it moves and turns continuously (odometry
	// sampled at 10 Hz and interpolated to a frame's time then agrees
	// with the frame's pose).
	m_heading.assign(m_points.size(), 0.0);
	for (size_t k = 0; k < m_points.size(); k++)
	{
		size_t a = k, b = k;
		while (a > 0 && m_cumulative[k] - m_cumulative[a] < 1e-6) a--;
		while (b + 1 < m_points.size() && m_cumulative[b] - m_cumulative[k] < 1e-6) b++;
		const double yaw = std::atan2(m_points[b][1] - m_points[a][1], m_points[b][0] - m_points[a][0]);
		m_heading[k] = k == 0 ? yaw : m_heading[k - 1] + std::remainder(yaw - m_heading[k - 1], 2 * M_PI);
	}

	speedProfile();

	// Step and leg spans in arc length, from the apex of each one's first
	// waypoint.
	auto arcOfWaypoint = [&](size_t wi)
	{
		if (wi == 0) return 0.0;
		if (wi + 1 >= w.size()) return length();
		return corner_at[wi - 1];
	};
	m_step_start_m.clear();
	for (size_t mark : m_step_marks) m_step_start_m.push_back(arcOfWaypoint(mark));
	m_step_start_m.push_back(length());
	m_legs.clear();
	for (size_t l = 0; l < m_plan.legs.size(); l++)
	{
		const size_t first = m_plan.legs[l].first_step;
		const size_t next = l + 1 < m_plan.legs.size() ? m_plan.legs[l + 1].first_step : m_plan.steps.size();
		m_legs.push_back({m_plan.legs[l].name, m_plan.legs[l].note, m_step_start_m[first], m_step_start_m[next]});
	}
}

void Route::speedProfile()
{
	// Curvature from the heading change over about 2 m of path; the speed
	// that keeps the lateral acceleration under 2 m/s^2 (never under 1 m/s:
	// a vehicle crawls round the sharpest turns), then limited by 1.5 m/s^2
	// of braking and acceleration.
	const size_t n = m_points.size();
	std::vector<double> heading(n, 0.0), v(n, m_speed);
	for (size_t k = 0; k + 1 < n; k++)
	{
		const double dx = m_points[k + 1][0] - m_points[k][0], dy = m_points[k + 1][1] - m_points[k][1];
		heading[k] = std::hypot(dx, dy) > 1e-9 ? std::atan2(dy, dx) : (k > 0 ? heading[k - 1] : 0.0);
	}
	if (n > 1) heading[n - 1] = heading[n - 2];
	const size_t w = 4;
	for (size_t k = 0; k < n; k++)
	{
		const size_t a = k >= w ? k - w : 0, b = std::min(n - 1, k + w);
		const double ds = m_cumulative[b] - m_cumulative[a];
		if (ds <= 0) continue;
		const double curvature = std::abs(std::remainder(heading[b] - heading[a], 2 * M_PI)) / ds;
		if (curvature > 1e-6) v[k] = std::clamp(std::sqrt(2.0 / curvature), 1.0, m_speed);
	}
	const double accel = 1.5;
	for (size_t k = 1; k < n; k++)
		v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2 * accel * (m_cumulative[k] - m_cumulative[k - 1])));
	for (size_t k = n - 1; k-- > 0;)
		v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2 * accel * (m_cumulative[k + 1] - m_cumulative[k])));
	m_time.assign(n, 0.0);
	for (size_t k = 1; k < n; k++) m_time[k] = m_time[k - 1] + (m_cumulative[k] - m_cumulative[k - 1]) / ((v[k - 1] + v[k]) / 2);
}

double Route::timeAt(double s) const
{
	if (s <= 0) return 0;
	if (s >= length()) return duration();
	const auto [k, f] = between(s);
	return m_time[k - 1] + f * (m_time[k] - m_time[k - 1]);
}

std::vector<RouteRevisit> Route::revisits() const
{
	std::vector<RouteRevisit> out;
	for (const PlannedRevisit& r : revisitsOf(m_world.network, m_plan))
	{
		RouteRevisit v{r.kind, r.where, m_step_start_m[r.step], m_step_start_m[r.step + 1],
					   m_step_start_m[r.earlier_step], m_step_start_m[r.earlier_step + 1], 0};
		if (r.kind == RevisitKind::Crossing)
		{
			v.end_m = v.start_m;
			v.earlier_end_m = v.earlier_start_m;
		}
		v.gap_s = timeAt(v.start_m) - timeAt(v.earlier_end_m);
		out.push_back(v);
	}
	return out;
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

std::pair<size_t, double> Route::between(double s) const
{
	const size_t k = sampleAfter(s);
	const double seg = m_cumulative[k] - m_cumulative[k - 1];
	return {k, seg > 0 ? std::clamp((s - m_cumulative[k - 1]) / seg, 0.0, 1.0) : 0};
}

std::array<double, 2> Route::pointAt(double s) const
{
	const auto [k, f] = between(s);
	return {m_points[k - 1][0] + f * (m_points[k][0] - m_points[k - 1][0]),
			m_points[k - 1][1] + f * (m_points[k][1] - m_points[k - 1][1])};
}

double Route::headingAt(double s) const
{
	const auto [k, f] = between(s);
	return std::remainder(m_heading[k - 1] + f * (m_heading[k] - m_heading[k - 1]), 2 * M_PI);
}

mrpt::math::TPose3D Route::poseAt(double t_s) const
{
	const double s = arcLengthAt(t_s);
	const auto [x, y] = pointAt(s);
	const double yaw = headingAt(s);
	const auto g = m_world.terrain.gradient(x, y);
	const double forward = g[0] * std::cos(yaw) + g[1] * std::sin(yaw);
	const double left = -g[0] * std::sin(yaw) + g[1] * std::cos(yaw);
	// MRPT's pitch turns x towards -z (nose down); roll turns y towards +z.
	return {x, y, m_world.terrain.height(x, y), yaw, -std::atan(forward), std::atan(left)};
}

mrpt::math::TPose3D Route::poseAtExtended(double t_s) const
{
	const double end = duration();
	if ((t_s >= 0 && t_s <= end) || end <= 0) return poseAt(t_s);
	// The velocity over the last (or first) few centimetres of the route.
	constexpr double kStepS = 0.01;
	const double at = t_s < 0 ? 0.0 : end;
	const double inside = t_s < 0 ? std::min(kStepS, end) : std::max(0.0, end - kStepS);
	mrpt::math::TPose3D p = poseAt(at);
	const mrpt::math::TPose3D q = poseAt(inside);
	const double f = (t_s - at) / (at - inside);
	p.x += (p.x - q.x) * f;
	p.y += (p.y - q.y) * f;
	p.z = m_world.terrain.height(p.x, p.y);
	return p;
}

}  // namespace placerec::sim
