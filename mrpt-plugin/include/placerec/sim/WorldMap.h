/* Multi-sensor place recognition (placerec). */
#pragma once

#include <string>

namespace placerec::sim
{
struct World;
class Route;

/** A plan view of the world: streets (junction numbers as in world.json),
 * buildings, trees, parked cars, and the route coloured by time from blue
 * (start) to red (end), with the start marked. At most 1600 pixels a side.
 * Written as PNG under a temporary name and renamed when complete; throws
 * std::runtime_error naming the file if it cannot be written. */
void writeWorldMap(const std::string& png_path, const World& world, const Route& route);

}  // namespace placerec::sim
