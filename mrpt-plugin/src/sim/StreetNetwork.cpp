/* Multi-sensor place recognition (placerec). */
// Street networks drawn from the seed. Every number comes from one
// SimRandom stream of the seed, so a seed is a network.
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/StreetNetwork.h>
#include <placerec/sim/World.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace placerec::sim
{
double Street::length() const
{
	double s = 0;
	for (size_t i = 1; i < points.size(); i++)
		s += std::hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]);
	return s;
}

int StreetNetwork::startOf(DirectedStreet d) const
{
	const Street& s = streets[size_t(streetOf(d))];
	return isReversed(d) ? s.to : s.from;
}

int StreetNetwork::endOf(DirectedStreet d) const
{
	const Street& s = streets[size_t(streetOf(d))];
	return isReversed(d) ? s.from : s.to;
}

std::vector<Point2> StreetNetwork::polyline(DirectedStreet d) const
{
	std::vector<Point2> p = streets[size_t(streetOf(d))].points;
	if (isReversed(d)) std::reverse(p.begin(), p.end());
	return p;
}

std::vector<std::vector<DirectedStreet>> StreetNetwork::outgoing() const
{
	std::vector<std::vector<DirectedStreet>> out(nodes.size());
	for (size_t s = 0; s < streets.size(); s++)
	{
		out[size_t(streets[s].from)].push_back(DirectedStreet(2 * s));
		out[size_t(streets[s].to)].push_back(DirectedStreet(2 * s + 1));
	}
	// The heading each directed street leaves its junction at.
	std::vector<double> heading(2 * streets.size());
	for (size_t s = 0; s < streets.size(); s++)
	{
		const auto& p = streets[s].points;
		const size_t n = p.size();
		heading[2 * s] = std::atan2(p[1][1] - p[0][1], p[1][0] - p[0][0]);
		heading[2 * s + 1] = std::atan2(p[n - 2][1] - p[n - 1][1], p[n - 2][0] - p[n - 1][0]);
	}
	for (auto& o : out)
		std::sort(o.begin(), o.end(),
				  [&](DirectedStreet a, DirectedStreet b) { return heading[size_t(a)] < heading[size_t(b)]; });
	return out;
}

namespace
{
/** Every face of the planar network as a cycle of directed streets with
 * the face on its left, and its signed area (positive: anticlockwise). */
struct Face
{
	std::vector<DirectedStreet> cycle;
	double area = 0;
};

std::vector<Face> allFaces(const StreetNetwork& n)
{
	const auto out = n.outgoing();
	std::vector<bool> seen(2 * n.streets.size(), false);
	std::vector<Face> faces;
	for (size_t start = 0; start < seen.size(); start++)
	{
		if (seen[start]) continue;
		Face f;
		DirectedStreet d = DirectedStreet(start);
		do
		{
			seen[size_t(d)] = true;
			f.cycle.push_back(d);
			const auto& at = out[size_t(n.endOf(d))];
			const size_t k = size_t(std::find(at.begin(), at.end(), reversedOf(d)) - at.begin());
			// The next street clockwise from the one we came by keeps the
			// face on the left.
			d = at[(k + at.size() - 1) % at.size()];
		} while (d != DirectedStreet(start) && f.cycle.size() <= seen.size());
		f.area = n.area(f.cycle);
		faces.push_back(std::move(f));
	}
	return faces;
}

bool usesAStreetTwice(const std::vector<DirectedStreet>& cycle)
{
	std::vector<int> s;
	for (DirectedStreet d : cycle) s.push_back(streetOf(d));
	std::sort(s.begin(), s.end());
	return std::adjacent_find(s.begin(), s.end()) != s.end();
}
}  // namespace

double StreetNetwork::area(const std::vector<DirectedStreet>& cycle) const
{
	double a = 0;
	for (DirectedStreet c : cycle)
	{
		const auto p = polyline(c);
		for (size_t i = 1; i < p.size(); i++) a += 0.5 * (p[i - 1][0] * p[i][1] - p[i][0] * p[i - 1][1]);
	}
	return a;
}

std::vector<std::vector<DirectedStreet>> StreetNetwork::blocks() const
{
	std::vector<std::vector<DirectedStreet>> b;
	for (Face& f : allFaces(*this))
		if (f.area > 0 && !usesAStreetTwice(f.cycle)) b.push_back(std::move(f.cycle));
	return b;
}

std::vector<DirectedStreet> StreetNetwork::boundary() const
{
	std::vector<Face> faces = allFaces(*this);
	const auto outer = std::min_element(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.area < b.area; });
	std::vector<DirectedStreet> ring;
	for (auto it = outer->cycle.rbegin(); it != outer->cycle.rend(); ++it) ring.push_back(reversedOf(*it));
	return ring;
}

std::vector<int> StreetNetwork::degrees() const
{
	std::vector<int> d(nodes.size(), 0);
	for (const Street& s : streets)
	{
		d[size_t(s.from)]++;
		d[size_t(s.to)]++;
	}
	return d;
}

std::array<double, 4> StreetNetwork::bounds() const
{
	std::array<double, 4> b{1e18, 1e18, -1e18, -1e18};
	for (const Street& s : streets)
		for (const Point2& p : s.points)
		{
			b[0] = std::min(b[0], p[0]);
			b[1] = std::min(b[1], p[1]);
			b[2] = std::max(b[2], p[0]);
			b[3] = std::max(b[3], p[1]);
		}
	return b;
}

namespace
{
/** Builds one network; member functions are the generation steps, in the
 * order they draw from the stream. */
class NetworkBuilder
{
   public:
	NetworkBuilder(Profile p, uint64_t seed, double route_length_m)
		: m_profile(p), m_length(route_length_m), m_rng(SimRandom::stream(seed, "street-network"))
	{
	}

	StreetNetwork build()
	{
		const bool lighting = m_profile == Profile::Lighting;
		const bool urban = m_profile == Profile::Urban;
		m_width = urban ? 12.0 : 6.0;
		m_gravel = !urban;
		if (lighting)
		{
			// One loop of 2 x 2 blocks, its perimeter the route length.
			m_spacing = std::max(40.0, m_length / 8);
			m_nx = m_ny = 3;
		}
		else
		{
			// About 2.3 route metres per street metre: most streets are driven
			// twice or more.
			m_spacing = urban ? m_rng.uniform(50, 75) : m_rng.uniform(110, 170);
			const double streets = m_length / 2.3 / m_spacing;
			m_nx = urban ? m_rng.integer(3, 5) : m_rng.integer(3, 4);
			m_ny = std::max(3, int(std::lround((streets + m_nx) / (2 * m_nx - 1))));
		}
		grid(lighting ? 0.6 : 1.0);
		if (!lighting)
		{
			removeStreets();
			diagonals(urban ? m_rng.integer(1, 2) : m_rng.integer(0, 1));
		}
		curves(lighting ? 0.25 : urban ? 0.3 : 0.6);
		if (!lighting)
		{
			deadEnds(urban ? m_rng.integer(1, 2) : m_rng.integer(1, 3));
			if (urban) roundabout();
		}
		rotate(m_rng.uniform(-M_PI / 4, M_PI / 4));
		return std::move(m_net);
	}

   private:
	int node(int i, int j) const { return j * m_nx + i; }
	bool onGridBorder(int n) const
	{
		const int i = n % m_nx, j = n / m_nx;
		return i == 0 || j == 0 || i == m_nx - 1 || j == m_ny - 1;
	}

	void addStreet(int a, int b)
	{
		m_net.streets.push_back({a, b, {m_net.nodes[size_t(a)], m_net.nodes[size_t(b)]}, m_width, m_gravel, false});
	}

	/** Rows and columns spaced unevenly, junctions jittered. */
	void grid(double unevenness)
	{
		std::vector<double> xs{0}, ys{0};
		for (int i = 1; i < m_nx; i++) xs.push_back(xs.back() + m_spacing * m_rng.uniform(1 - 0.3 * unevenness, 1 + 0.35 * unevenness));
		for (int j = 1; j < m_ny; j++) ys.push_back(ys.back() + m_spacing * m_rng.uniform(1 - 0.3 * unevenness, 1 + 0.35 * unevenness));
		const double jitter = 0.12 * m_spacing * unevenness;
		for (int j = 0; j < m_ny; j++)
			for (int i = 0; i < m_nx; i++)
				m_net.nodes.push_back({xs[size_t(i)] + m_rng.uniform(-jitter, jitter),
									   ys[size_t(j)] + m_rng.uniform(-jitter, jitter)});
		for (int j = 0; j < m_ny; j++)
			for (int i = 0; i < m_nx; i++)
			{
				if (i + 1 < m_nx) addStreet(node(i, j), node(i + 1, j));
				if (j + 1 < m_ny) addStreet(node(i, j), node(i, j + 1));
			}
	}

	bool connected() const
	{
		std::vector<std::vector<int>> adj(m_net.nodes.size());
		for (const Street& s : m_net.streets)
		{
			adj[size_t(s.from)].push_back(s.to);
			adj[size_t(s.to)].push_back(s.from);
		}
		std::vector<bool> seen(adj.size(), false);
		std::vector<int> stack{0};
		seen[0] = true;
		while (!stack.empty())
		{
			const int v = stack.back();
			stack.pop_back();
			for (int w : adj[size_t(v)])
				if (!seen[size_t(w)])
				{
					seen[size_t(w)] = true;
					stack.push_back(w);
				}
		}
		return std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
	}

	/** Interior streets left out: blocks merge, T-junctions appear. */
	void removeStreets()
	{
		const size_t budget = std::max<size_t>(1, m_net.streets.size() / 8);
		size_t removed = 0;
		for (size_t s = 0; s < m_net.streets.size() && removed < budget;)
		{
			const Street st = m_net.streets[s];
			const bool interior = !(onGridBorder(st.from) && onGridBorder(st.to));
			if (!interior || !m_rng.chance(0.15))
			{
				s++;
				continue;
			}
			const auto deg = m_net.degrees();
			if (deg[size_t(st.from)] <= 3 || deg[size_t(st.to)] <= 3)
			{
				s++;
				continue;
			}
			m_net.streets.erase(m_net.streets.begin() + long(s));
			if (connected())
				removed++;
			else
				m_net.streets.insert(m_net.streets.begin() + long(s++), st);
		}
	}

	bool hasStreet(int a, int b) const
	{
		for (const Street& s : m_net.streets)
			if ((s.from == a && s.to == b) || (s.from == b && s.to == a)) return true;
		return false;
	}

	/** Diagonals across whole blocks: junctions of five or more arms. */
	void diagonals(int count)
	{
		std::vector<int> used_cells;
		for (int tries = 0; tries < 40 && count > 0; tries++)
		{
			const int i = m_rng.integer(0, m_nx - 2), j = m_rng.integer(0, m_ny - 2);
			const bool rising = m_rng.chance(0.5);
			if (std::find(used_cells.begin(), used_cells.end(), node(i, j)) != used_cells.end()) continue;
			const int a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
			if (!(hasStreet(a, b) && hasStreet(b, c) && hasStreet(c, d) && hasStreet(d, a))) continue;
			used_cells.push_back(node(i, j));
			if (rising)
				addStreet(a, c);
			else
				addStreet(b, d);
			count--;
		}
	}

	/** Some streets bow sideways by up to a tenth of their length. */
	void curves(double probability)
	{
		for (Street& s : m_net.streets)
		{
			if (!m_rng.chance(probability)) continue;
			const Point2 a = s.points.front(), b = s.points.back();
			const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
			const double bow = m_rng.uniform(-0.1, 0.1) * len;
			const Point2 normal{-(b[1] - a[1]) / len, (b[0] - a[0]) / len};
			const int pieces = std::max(4, int(std::ceil(len / 5)));
			s.points.clear();
			for (int k = 0; k <= pieces; k++)
			{
				const double u = double(k) / pieces, off = bow * std::sin(M_PI * u);
				s.points.push_back({a[0] + (b[0] - a[0]) * u + normal[0] * off, a[1] + (b[1] - a[1]) * u + normal[1] * off});
			}
		}
	}

	/** Short streets out of the grid's border that lead nowhere. */
	void deadEnds(int count)
	{
		std::vector<int> used;
		const auto deg = m_net.degrees();
		for (int tries = 0; tries < 40 && count > 0; tries++)
		{
			const int n = m_rng.integer(0, m_nx * m_ny - 1);
			const int i = n % m_nx, j = n / m_nx;
			// A border node that is not a corner, leaving straight outwards.
			const bool side = (i == 0 || i == m_nx - 1) != (j == 0 || j == m_ny - 1);
			if (!side || deg[size_t(n)] < 2 || std::find(used.begin(), used.end(), n) != used.end()) continue;
			Point2 dir{i == 0 ? -1.0 : i == m_nx - 1 ? 1.0 : 0.0, j == 0 ? -1.0 : j == m_ny - 1 ? 1.0 : 0.0};
			const double len = m_spacing * m_rng.uniform(0.4, 0.7);
			const Point2 p = m_net.nodes[size_t(n)];
			m_net.nodes.push_back({p[0] + dir[0] * len, p[1] + dir[1] * len});
			addStreet(n, int(m_net.nodes.size()) - 1);
			used.push_back(n);
			count--;
		}
	}

	/** One interior four-way junction becomes a roundabout: its arms end on
	 * a one-way ring driven anticlockwise (right-hand traffic). */
	void roundabout()
	{
		const auto deg = m_net.degrees();
		std::vector<int> candidates;
		for (int n = 0; n < m_nx * m_ny; n++)
			if (!onGridBorder(n) && deg[size_t(n)] == 4) candidates.push_back(n);
		if (candidates.empty()) return;
		const int c = candidates[size_t(m_rng.integer(0, int(candidates.size()) - 1))];
		const Point2 centre = m_net.nodes[size_t(c)];
		const double radius = 15;
		struct Arm
		{
			double angle;
			int node;
		};
		std::vector<Arm> arms;
		for (Street& s : m_net.streets)
		{
			if (s.from != c && s.to != c) continue;
			// Walk from the centre outwards; cut where the ring is crossed.
			const bool at_start = s.from == c;
			if (!at_start) std::reverse(s.points.begin(), s.points.end());
			size_t k = 1;
			while (k < s.points.size() &&
				   std::hypot(s.points[k][0] - centre[0], s.points[k][1] - centre[1]) < radius)
				k++;
			const Point2 a = s.points[k - 1], b = s.points[k];
			const double da = std::hypot(a[0] - centre[0], a[1] - centre[1]);
			const double db = std::hypot(b[0] - centre[0], b[1] - centre[1]);
			const double u = (radius - da) / (db - da);
			const Point2 cut{a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u};
			s.points.erase(s.points.begin(), s.points.begin() + long(k));
			s.points.insert(s.points.begin(), cut);
			const int ring_node = arms.empty() ? c : int(m_net.nodes.size());
			if (arms.empty())
				m_net.nodes[size_t(c)] = cut;
			else
				m_net.nodes.push_back(cut);
			if (at_start)
				s.from = ring_node;
			else
			{
				s.to = ring_node;
				std::reverse(s.points.begin(), s.points.end());
			}
			arms.push_back({std::atan2(cut[1] - centre[1], cut[0] - centre[0]), ring_node});
		}
		std::sort(arms.begin(), arms.end(), [](const Arm& a, const Arm& b) { return a.angle < b.angle; });
		for (size_t k = 0; k < arms.size(); k++)
		{
			const Arm& a = arms[k];
			const Arm& b = arms[(k + 1) % arms.size()];
			double span = b.angle - a.angle;
			if (span <= 0) span += 2 * M_PI;
			Street ring{a.node, b.node, {}, 8.0, m_gravel, true};
			const int pieces = std::max(3, int(std::ceil(span * radius / 3)));
			for (int i = 0; i <= pieces; i++)
			{
				const double t = a.angle + span * i / pieces;
				ring.points.push_back({centre[0] + radius * std::cos(t), centre[1] + radius * std::sin(t)});
			}
			ring.points.front() = m_net.nodes[size_t(a.node)];
			ring.points.back() = m_net.nodes[size_t(b.node)];
			m_net.streets.push_back(std::move(ring));
		}
		m_net.roundabout_centre = centre;
		m_net.roundabout_radius_m = radius;
	}

	void rotate(double angle)
	{
		const double c = std::cos(angle), s = std::sin(angle);
		auto turn = [&](Point2& p) { p = {c * p[0] - s * p[1], s * p[0] + c * p[1]}; };
		for (Point2& p : m_net.nodes) turn(p);
		for (Street& st : m_net.streets)
			for (Point2& p : st.points) turn(p);
		turn(m_net.roundabout_centre);
	}

	Profile m_profile;
	double m_length;
	SimRandom m_rng;
	StreetNetwork m_net;
	double m_spacing = 60, m_width = 12;
	bool m_gravel = false;
	int m_nx = 3, m_ny = 3;
};
}  // namespace

StreetNetwork generateStreetNetwork(Profile profile, uint64_t seed, double route_length_m)
{
	return NetworkBuilder(profile, seed, route_length_m).build();
}

}  // namespace placerec::sim
