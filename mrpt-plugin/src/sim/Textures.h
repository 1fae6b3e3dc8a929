/* Multi-sensor place recognition (placerec). */
#pragma once
// Procedural textures of the simulated worlds (private to the renderer).

#include <placerec/sim/Daylight.h>
#include <placerec/sim/World.h>

#include <opencv2/core.hpp>

namespace placerec::sim
{
/** A building's four walls side by side (lengths `walls`, metres), at
 * `px_per_m`; every window, door and sign drawn from the style's seed, so
 * twins share a look but no two windows of one facade are alike. BGR. */
cv::Mat facadeTexture(const FacadeStyle& style, const double walls[4], double height_m, double px_per_m);
/** One piece of road, `length_m` long, across its width. */
cv::Mat roadTexture(bool gravel, double width_m, double length_m, uint64_t seed);
/** A patch of ground of the given cover, `width_m` x `height_m` at
 * `px_per_m` (its rows, if any, along the width); every seed its own. */
cv::Mat groundPatch(GroundCover cover, double width_m, double height_m, double px_per_m, uint64_t seed);
/** Leaves for crowns, hedges and bushes, 4 m square; four variants of
 * colour. */
cv::Mat leafTexture(int variant, uint64_t seed);
/** A strip of sky with clouds, tinted by the time of day. */
cv::Mat skyTexture(const Daylight& light, uint64_t seed);

}  // namespace placerec::sim
