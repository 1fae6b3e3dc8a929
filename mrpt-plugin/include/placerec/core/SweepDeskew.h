/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>
#include <placerec/core/Trajectory.h>

namespace placerec
{
/** What deskewSweep did with a sweep. */
enum class SweepDeskew
{
	/** Every point moved into the sensor frame at the sweep's timestamp. */
	Compensated,
	/** Nothing to do: an unorganised cloud, no firing times, or a sweep
	 * already compensated. */
	NoFiringTimes,
	/** Left as it was: the trajectory does not say where the vehicle was
	 * over the sweep (no poses around it, or a gap). */
	MotionUnknown,
};

/** How far past either end of a trajectory deskewSweep carries its end
 * motion on (a sweep's last columns fire before the odometry of their
 * instant is read), and the widest gap between two poses it interpolates
 * across. */
constexpr double kDeskewMaxExtrapolationS = 0.25;
constexpr double kDeskewMaxGapS = 0.5;

/** Takes the vehicle's motion while the sensor turned out of a sweep: each
 * column, fired at its own instant (LidarCloud::sweep_duration_s), is moved
 * from the sensor frame of that instant into the sensor frame at the
 * sweep's timestamp_s, by the vehicle's poses at both instants in
 * `vehicle_motion` (T_world_vehicle; odometry serves, only its motion over
 * a tenth of a second counts). Poses between samples are interpolated, and
 * up to kDeskewMaxExtrapolationS past the trajectory's ends extrapolated at
 * its end samples' velocity. The neighbours' points are left alone (they
 * are placed from compensated sweeps). On Compensated, sets
 * `motion_compensated`. */
SweepDeskew deskewSweep(LidarCloud& cloud, const Trajectory& vehicle_motion);

}  // namespace placerec
