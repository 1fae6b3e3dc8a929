/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/StreetNetwork.h>

#include <cstdint>
#include <string>
#include <vector>

namespace placerec::sim
{
/** How a stretch of the route relates to what was driven before. */
enum class RevisitKind
{
	/** Along a street driven before, the same way (same lane). */
	SameDirection,
	/** Along a street driven before, the other way (the other lane). */
	OppositeDirection,
	/** Through a junction passed before, on none of the streets of any
	 * earlier pass: the vehicle crosses (or turns across) an earlier path. */
	Crossing
};
const char* revisitKindName(RevisitKind k);

/** One leg of the plan: a block driven round, the way to it, or a drive
 * out to somewhere new. */
struct PlannedLeg
{
	std::string name, note;
	size_t first_step = 0;
};

/** One revisit in plan terms: step `step` (for a crossing, the junction
 * entered at the start of that step) against step `earlier_step`. */
struct PlannedRevisit
{
	RevisitKind kind;
	size_t step = 0, earlier_step = 0;
	/** The street (street revisits) or junction (crossings). */
	int where = 0;
};

/** The streets driven, in order, and the legs they form. */
struct RoutePlan
{
	std::vector<DirectedStreet> steps;
	std::vector<PlannedLeg> legs;
};

/** Plans a drive of about `route_length_m` over the network, drawn from the
 * seed: a first block loop, then loops around new blocks (their shared
 * streets driven the other way), earlier blocks again in either direction,
 * drives out to far junctions (crossings), and last the first block once
 * more (the long-gap revisit). Never turns back on a street, never enters a
 * dead end, drives one-way streets their way. The lighting profile drives
 * the network's outline once. Among the first plans the seed draws, the
 * first with revisits of every kind is returned. */
RoutePlan planRoute(const StreetNetwork& network, Profile profile, uint64_t seed, double route_length_m);

/** Every revisit of the plan: each step along a street driven before
 * (against the latest earlier traversal), and each junction pass that
 * crosses earlier passes (against the latest). */
std::vector<PlannedRevisit> revisitsOf(const StreetNetwork& network, const RoutePlan& plan);

}  // namespace placerec::sim
