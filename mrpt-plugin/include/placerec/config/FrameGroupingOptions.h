/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How lidar and camera observations are paired into frames. */
struct FrameGroupingOptions : public OptionsBase<FrameGroupingOptions>
{
	static constexpr const char* kSection = "frame_grouping";

	/** A lidar scan and a stereo pair whose timestamps differ by at most this
	 * form one frame; otherwise each forms a single-sensor frame. */
	double max_time_difference_s = 0.05;
	/** Only observations with these sensor labels are used; empty = any. */
	std::string lidar_sensor_label;
	std::string camera_sensor_label;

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
	}
};

}  // namespace placerec
