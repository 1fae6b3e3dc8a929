/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/RoutePlan.h>
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/World.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace placerec::sim
{
const char* revisitKindName(RevisitKind k)
{
	switch (k)
	{
		case RevisitKind::SameDirection: return "same_direction";
		case RevisitKind::OppositeDirection: return "opposite_direction";
		case RevisitKind::Crossing: return "crossing";
	}
	return "unknown";
}

namespace
{
/** A block loop in one orientation. */
struct Loop
{
	size_t block = 0;
	bool clockwise = false;
	std::vector<DirectedStreet> cycle;

	std::string describe() const { return "block " + std::to_string(block) + (clockwise ? " clockwise" : " anticlockwise"); }
};

class Planner
{
   public:
	Planner(const StreetNetwork& n, SimRandom& rng, double length)
		: m_net(n), m_rng(rng), m_target(length), m_out(n.outgoing()), m_degree(n.degrees())
	{
		// Blocks a car can drive round: big enough to be a block (not the
		// roundabout's island), every street drivable in that orientation.
		const auto blocks = n.blocks();
		for (size_t b = 0; b < blocks.size(); b++)
		{
			if (n.area(blocks[b]) < 800) continue;
			std::vector<DirectedStreet> cw;
			for (auto it = blocks[b].rbegin(); it != blocks[b].rend(); ++it) cw.push_back(reversedOf(*it));
			m_blocks.push_back({drivable(blocks[b]) ? blocks[b] : std::vector<DirectedStreet>{},
								drivable(cw) ? cw : std::vector<DirectedStreet>{}});
		}
	}

	RoutePlan plan()
	{
		RoutePlan p;
		if (m_blocks.empty()) return p;
		m_plan = &p;
		// First loop.
		const Loop first = loopOf(size_t(m_rng.integer(0, int(m_blocks.size()) - 1)), m_rng.chance(0.5));
		std::vector<DirectedStreet> cycle = first.cycle;
		std::rotate(cycle.begin(), cycle.begin() + m_rng.integer(0, int(cycle.size()) - 1), cycle.end());
		addLeg("first loop", first.describe(), cycle);
		m_driven.push_back(first);

		const double first_length = lengthOf(first.cycle);
		for (int guard = 0; guard < 400 && m_length < m_target - first_length - 80; guard++)
		{
			const double pick = m_rng.uniform();
			if (pick < 0.35)
				newLoop();
			else if (pick < 0.6)
				drivenLoop(true);
			else if (pick < 0.75)
				drivenLoop(false);
			else
				explore();
		}
		// Last, the first block again after the longest gap, whichever way
		// it can be driven (the other way when both can).
		const bool other = !m_blocks[first.block][first.clockwise ? 0 : 1].empty() && m_rng.chance(0.6);
		driveLoop(loopOf(first.block, other ? !first.clockwise : first.clockwise),
				  other ? "first block, the other way, last" : "first block again, last");
		return p;
	}

   private:
	bool drivable(const std::vector<DirectedStreet>& cycle) const
	{
		return std::all_of(cycle.begin(), cycle.end(), [&](DirectedStreet d) { return m_net.drivable(d); });
	}

	double lengthOf(const std::vector<DirectedStreet>& s) const
	{
		double l = 0;
		for (DirectedStreet d : s) l += m_net.length(d);
		return l;
	}

	/** Block b in the orientation asked for, or the other if only that one
	 * is drivable. */
	Loop loopOf(size_t b, bool clockwise) const
	{
		if (m_blocks[b][clockwise ? 1 : 0].empty()) clockwise = !clockwise;
		return {b, clockwise, m_blocks[b][clockwise ? 1 : 0]};
	}

	void addLeg(const std::string& name, const std::string& note, const std::vector<DirectedStreet>& steps)
	{
		if (steps.empty()) return;
		m_plan->legs.push_back({name, note, m_plan->steps.size()});
		for (DirectedStreet d : steps)
		{
			m_plan->steps.push_back(d);
			m_length += m_net.length(d);
		}
	}

	/** Cheapest way from the end of the last step to any of `goals`, the
	 * goal street included; no U-turns, no dead ends, one-ways their way.
	 * Street costs are scaled by a factor drawn per street, so that two
	 * connectors between the same places need not be the same. */
	std::vector<DirectedStreet> connector(const std::vector<DirectedStreet>& goals)
	{
		const DirectedStreet from = m_plan->steps.back();
		const size_t n = 2 * m_net.streets.size();
		std::vector<double> weight(n), cost(n, std::numeric_limits<double>::infinity());
		for (double& w : weight) w = m_rng.uniform(1.0, 1.6);
		std::vector<int> previous(n, -1);
		using Entry = std::pair<double, DirectedStreet>;
		std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
		cost[size_t(from)] = 0;
		open.push({0, from});
		while (!open.empty())
		{
			const auto [c, d] = open.top();
			open.pop();
			if (c > cost[size_t(d)]) continue;
			if (d != from && std::find(goals.begin(), goals.end(), d) != goals.end())
			{
				std::vector<DirectedStreet> path;
				for (DirectedStreet k = d; k != from; k = previous[size_t(k)]) path.push_back(k);
				std::reverse(path.begin(), path.end());
				return path;
			}
			for (DirectedStreet e : m_out[size_t(m_net.endOf(d))])
			{
				if (e == reversedOf(d) || !m_net.drivable(e) || m_degree[size_t(m_net.endOf(e))] < 2) continue;
				const double ce = c + m_net.length(e) * weight[size_t(e)];
				if (ce < cost[size_t(e)])
				{
					cost[size_t(e)] = ce;
					previous[size_t(e)] = d;
					open.push({ce, e});
				}
			}
		}
		return {};
	}

	/** Drives to the loop (entering it wherever is nearest) and round it. */
	bool driveLoop(const Loop& loop, const std::string& name)
	{
		std::vector<DirectedStreet> path = connector(loop.cycle);
		if (path.empty()) return false;
		const DirectedStreet entry = path.back();
		path.pop_back();
		addLeg("connector", "to block " + std::to_string(loop.block), path);
		std::vector<DirectedStreet> cycle = loop.cycle;
		std::rotate(cycle.begin(), std::find(cycle.begin(), cycle.end(), entry), cycle.end());
		addLeg(name, loop.describe(), cycle);
		m_driven.push_back(loop);
		return true;
	}

	bool sharesAStreet(size_t a, size_t b) const
	{
		for (DirectedStreet x : m_blocks[a][0].empty() ? m_blocks[a][1] : m_blocks[a][0])
			for (DirectedStreet y : m_blocks[b][0].empty() ? m_blocks[b][1] : m_blocks[b][0])
				if (streetOf(x) == streetOf(y)) return true;
		return false;
	}

	bool wasDriven(size_t b) const
	{
		return std::any_of(m_driven.begin(), m_driven.end(), [&](const Loop& l) { return l.block == b; });
	}

	/** A block not driven yet, next to one that was when there is one: its
	 * shared street is then driven again the other way. */
	void newLoop()
	{
		std::vector<size_t> next, any;
		for (size_t b = 0; b < m_blocks.size(); b++)
		{
			if (wasDriven(b)) continue;
			any.push_back(b);
			for (const Loop& l : m_driven)
				if (sharesAStreet(b, l.block))
				{
					next.push_back(b);
					break;
				}
		}
		const auto& from = next.empty() ? any : next;
		if (from.empty()) return explore();
		const size_t b = from[size_t(m_rng.integer(0, int(from.size()) - 1))];
		driveLoop(loopOf(b, false), "new block");
	}

	/** A block driven before, again the same way or the other way round. */
	void drivenLoop(bool other_way)
	{
		const Loop& l = m_driven[size_t(m_rng.integer(0, int(m_driven.size()) - 1))];
		if (&l == &m_driven.back() && m_driven.size() > 1) return;
		const Loop again = loopOf(l.block, other_way ? !l.clockwise : l.clockwise);
		const bool reversed = again.clockwise != l.clockwise;
		driveLoop(again, reversed ? "block again, the other way" : "block again, the same way");
	}

	/** Out to a far junction, crossing whatever lies between. */
	void explore()
	{
		const auto here = m_net.nodes[size_t(m_net.endOf(m_plan->steps.back()))];
		std::vector<std::pair<double, int>> far;
		for (size_t v = 0; v < m_net.nodes.size(); v++)
			if (m_degree[v] >= 3)
				far.push_back({-std::hypot(m_net.nodes[v][0] - here[0], m_net.nodes[v][1] - here[1]), int(v)});
		if (far.empty()) return;
		std::sort(far.begin(), far.end());
		const int target = far[size_t(m_rng.integer(0, std::max(0, int(far.size()) / 3 - 1)))].second;
		std::vector<DirectedStreet> goals;
		for (size_t d = 0; d < 2 * m_net.streets.size(); d++)
			if (m_net.endOf(DirectedStreet(d)) == target) goals.push_back(DirectedStreet(d));
		addLeg("drive out", "to junction " + std::to_string(target), connector(goals));
	}

	const StreetNetwork& m_net;
	SimRandom& m_rng;
	double m_target, m_length = 0;
	std::vector<std::vector<DirectedStreet>> m_out;
	std::vector<int> m_degree;
	/** Per block: its anticlockwise and clockwise cycles (empty where not
	 * drivable). */
	std::vector<std::array<std::vector<DirectedStreet>, 2>> m_blocks;
	std::vector<Loop> m_driven;
	RoutePlan* m_plan = nullptr;
};

bool hasEveryKind(const StreetNetwork& n, const RoutePlan& p)
{
	bool seen[3] = {false, false, false};
	for (const PlannedRevisit& r : revisitsOf(n, p)) seen[int(r.kind)] = true;
	return seen[0] && seen[1] && seen[2];
}
}  // namespace

RoutePlan planRoute(const StreetNetwork& network, Profile profile, uint64_t seed, double route_length_m)
{
	if (profile == Profile::Lighting)
	{
		RoutePlan p;
		p.steps = network.boundary();
		p.legs.push_back({"loop", "the network's outline, driven once per hour", 0});
		return p;
	}
	SimRandom rng = SimRandom::stream(seed, "route-plan");
	RoutePlan best;
	for (int attempt = 0; attempt < 12; attempt++)
	{
		RoutePlan p = Planner(network, rng, route_length_m).plan();
		if (hasEveryKind(network, p)) return p;
		if (attempt == 0) best = std::move(p);
	}
	return best;
}

std::vector<PlannedRevisit> revisitsOf(const StreetNetwork& n, const RoutePlan& plan)
{
	std::vector<PlannedRevisit> out;
	const auto& s = plan.steps;
	// Street revisits.
	for (size_t k = 0; k < s.size(); k++)
		for (size_t j = k; j-- > 0;)
			if (streetOf(s[j]) == streetOf(s[k]))
			{
				out.push_back({s[j] == s[k] ? RevisitKind::SameDirection : RevisitKind::OppositeDirection, k, j,
							   streetOf(s[k])});
				break;
			}
	// Junction passes: pass k enters step k's start node, arriving by step
	// k - 1 (none for the route's start).
	auto streetsOfPass = [&](size_t k)
	{
		std::array<int, 2> a{streetOf(s[k]), k > 0 ? streetOf(s[k - 1]) : -1};
		return a;
	};
	for (size_t k = 1; k < s.size(); k++)
	{
		const int node = n.startOf(s[k]);
		const auto mine = streetsOfPass(k);
		bool passed = false, shared = false;
		size_t latest = 0;
		for (size_t j = 0; j + 1 < k; j++)
		{
			if (n.startOf(s[j]) != node) continue;
			passed = true;
			latest = j;
			for (int a : streetsOfPass(j))
				if (a >= 0 && (a == mine[0] || a == mine[1])) shared = true;
		}
		if (passed && !shared) out.push_back({RevisitKind::Crossing, k, latest, node});
	}
	std::sort(out.begin(), out.end(), [](const PlannedRevisit& a, const PlannedRevisit& b)
			  { return a.step != b.step ? a.step < b.step : int(a.kind) < int(b.kind); });
	return out;
}

}  // namespace placerec::sim
