/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/StreetNetwork.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace placerec::sim
{
/** A street's centre line by arc length: where a distance along it, and an
 * offset to its left, put a thing beside the road, and which way it faces. */
class StreetAxis
{
   public:
	explicit StreetAxis(const Street& s) : StreetAxis(s.points) {}
	explicit StreetAxis(const std::vector<Point2>& points) : m_points(points), m_cumulative{0}
	{
		for (size_t k = 1; k < m_points.size(); k++)
			m_cumulative.push_back(m_cumulative.back() + std::hypot(m_points[k][0] - m_points[k - 1][0],
																	  m_points[k][1] - m_points[k - 1][1]));
	}
	double length() const { return m_cumulative.back(); }
	Point2 at(double t, double left) const
	{
		const size_t k = piece(t);
		const double seg = m_cumulative[k + 1] - m_cumulative[k];
		const double f = seg > 0 ? (t - m_cumulative[k]) / seg : 0;
		const double dx = (m_points[k + 1][0] - m_points[k][0]) / seg, dy = (m_points[k + 1][1] - m_points[k][1]) / seg;
		return {m_points[k][0] + f * (m_points[k + 1][0] - m_points[k][0]) - dy * left,
				m_points[k][1] + f * (m_points[k + 1][1] - m_points[k][1]) + dx * left};
	}
	double yaw(double t) const
	{
		const size_t k = piece(t);
		return std::atan2(m_points[k + 1][1] - m_points[k][1], m_points[k + 1][0] - m_points[k][0]);
	}

   private:
	size_t piece(double t) const
	{
		const size_t k = size_t(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), t) - m_cumulative.begin());
		return std::clamp<size_t>(k, 1, m_points.size() - 1) - 1;
	}
	std::vector<Point2> m_points;
	std::vector<double> m_cumulative;
};

/** The polyline `left` metres to the left of `points` (negative: to the
 * right): each vertex moved along the bisector of its two segments' normals
 * as far as keeps both segments `left` away (the mitre, at most three times
 * `left` in the sharpest turns). */
inline std::vector<Point2> offsetPolyline(const std::vector<Point2>& points, double left)
{
	const size_t n = points.size();
	std::vector<Point2> normals;  // of each segment, to its left
	for (size_t k = 0; k + 1 < n; k++)
	{
		const double dx = points[k + 1][0] - points[k][0], dy = points[k + 1][1] - points[k][1];
		const double len = std::max(1e-9, std::hypot(dx, dy));
		normals.push_back({-dy / len, dx / len});
	}
	std::vector<Point2> out(n);
	for (size_t k = 0; k < n; k++)
	{
		const Point2 a = normals[k == 0 ? 0 : k - 1], b = normals[std::min(k, normals.size() - 1)];
		double mx = a[0] + b[0], my = a[1] + b[1];
		const double m = std::hypot(mx, my);
		if (m < 1e-9) mx = a[0], my = a[1];
		else mx /= m, my /= m;
		const double along = std::max(1.0 / 3.0, mx * a[0] + my * a[1]);
		out[k] = {points[k][0] + mx * left / along, points[k][1] + my * left / along};
	}
	return out;
}

}  // namespace placerec::sim
