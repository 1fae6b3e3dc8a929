/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How lidar and camera observations are paired into frames, and which
 * frames the pipeline takes (FrameSelector). */
struct FrameGroupingOptions : public OptionsBase<FrameGroupingOptions>
{
	static constexpr const char* kSection = "frame_grouping";

	/** A lidar scan and a stereo pair whose timestamps differ by at most this
	 * form one frame; otherwise each forms a single-sensor frame. */
	double max_time_difference_s = 0.05;
	/** Only observations with these sensor labels are used; empty = any. */
	std::string lidar_sensor_label;
	std::string camera_sensor_label;
	/** A frame is taken once the vehicle has driven this far since the
	 * last frame taken (odometry, metres) and this long has passed
	 * (seconds); 0 and 0: every frame. Sensors faster than the place
	 * scale (a 10 Hz lidar at 8 m/s) give frames under a metre apart. */
	double min_spacing_m = 0;
	double min_interval_s = 0;

	template <class V>
	void visitFields(V& v)
	{
		v.real(
			"max_time_difference_s", max_time_difference_s, 0.0, 10.0,
			"lidar/camera pairing tolerance, seconds");
		v.text(
			"lidar_sensor_label", lidar_sensor_label,
			"lidar observations' sensorLabel (empty: any)");
		v.text(
			"camera_sensor_label", camera_sensor_label,
			"stereo observations' sensorLabel (empty: any)");
		v.real(
			"min_spacing_m", min_spacing_m, 0.0, 1000.0,
			"take a frame once odometry has moved this far since the last one taken, metres (0: any)");
		v.real(
			"min_interval_s", min_interval_s, 0.0, 3600.0,
			"and once this long has passed since it, seconds (0: any)");
	}
};

}  // namespace placerec
