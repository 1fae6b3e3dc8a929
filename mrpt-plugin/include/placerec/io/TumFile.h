/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/Trajectory.h>

#include <string>

namespace placerec
{
/** TUM RGB-D trajectory format, as `evo` reads it: one pose per line,
 * `timestamp x y z qx qy qz qw` (seconds, metres, unit quaternion), lines
 * starting with '#' are comments. */
Trajectory readTumTrajectory(const std::string& path);

/** Writes atomically (temporary file, then rename); 9 decimals for times,
 * 6 for positions, 9 for quaternions. */
void writeTumTrajectory(const std::string& path, const Trajectory& trajectory);

}  // namespace placerec
