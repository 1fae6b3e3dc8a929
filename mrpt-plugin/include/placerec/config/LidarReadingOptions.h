/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How lidar observations become clouds (LidarAdaptor.h). */
struct LidarReadingOptions : public OptionsBase<LidarReadingOptions>
{
	static constexpr const char* kSection = "lidar_reading";

	/** Beam table used when an observation names no model it knows: a
	 * CObservationVelodyneScan without calibration and no model byte, or a
	 * CObservationRotatingScan with an unknown `lidarModel`. */
	std::string default_lidar_model = "VLP16";
	/** Returns closer than this are dropped (MRPT's Velodyne default, 1 m,
	 * removes the vehicle's own body). */
	double min_range_m = 1.0;
	double max_range_m = 130.0;

	template <class V>
	void visitFields(V& v)
	{
		v.choice(
			"default_lidar_model", default_lidar_model,
			{"VLP16", "HDL32", "HDL64", "PLACEREC_SIM32", "PLACEREC_SIM64",
			 "PLACEREC_SIM_HDL64E", "PLACEREC_SIM_HDL32E", "PLACEREC_SIM_VLP16"},
			"beam table when the observation names none");
		v.real("min_range_m", min_range_m, 0.0, 1000.0, "metres");
		v.real("max_range_m", max_range_m, 0.1, 1000.0, "metres");
	}
};

}  // namespace placerec
