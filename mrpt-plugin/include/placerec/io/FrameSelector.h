/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/FrameGroupingOptions.h>
#include <placerec/core/Trajectory.h>

#include <optional>

namespace placerec
{
struct SensorFrame;

/** Chooses the frames the pipeline takes from a drive's frames in time
 * order (FrameGroupingOptions::min_spacing_m, min_interval_s): the first,
 * then each one once the vehicle has driven min_spacing_m along its
 * odometry since the last one taken and min_interval_s has passed. The
 * distance is summed over every frame's odometry pose, taken or not, so a
 * curve counts its length, not its chord. A frame without an odometry pose
 * is taken (nothing says the vehicle stood still) and counted. */
class FrameSelector
{
   public:
	explicit FrameSelector(const FrameGroupingOptions& options);

	/** False when both are 0: every frame is taken. */
	bool selecting() const { return m_min_spacing_m > 0 || m_min_interval_s > 0; }

	/** Whether to take `frame`; `odometry` must reach its time. Call once
	 * per frame, in time order. */
	bool take(const SensorFrame& frame, const Trajectory& odometry);

	/** Frames taken because their spacing could not be known. */
	size_t takenWithoutOdometry() const { return m_without_odometry; }

   private:
	double m_min_spacing_m = 0, m_min_interval_s = 0;
	std::optional<double> m_last_taken_s;
	std::optional<mrpt::math::TPose3D> m_last_pose;
	double m_driven_m = 0;	///< since the last frame taken
	size_t m_without_odometry = 0;
};

}  // namespace placerec
