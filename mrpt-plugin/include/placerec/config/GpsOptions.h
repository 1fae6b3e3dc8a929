/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How GPS fixes become positions in a local ENU frame (MotionAdaptor.h). */
struct GpsOptions : public OptionsBase<GpsOptions>
{
	static constexpr const char* kSection = "gps";

	/** "first_fix": the ENU origin is the drive's first valid fix;
	 * "fixed": the origin given below. */
	std::string origin = "first_fix";
	double origin_latitude_deg = 0;
	double origin_longitude_deg = 0;
	double origin_height_m = 0;
	/** GGA fix quality below this is ignored (1: GPS, 2: DGPS, 4: RTK). */
	int min_fix_quality = 1;
	/** The receiver to use; empty: the first GPS label met in the drive
	 * (vehicles often carry several receivers, whose tracks must not mix). */
	std::string sensor_label;

	template <class V>
	void visitFields(V& v)
	{
		v.choice(
			"origin", origin, {"first_fix", "fixed"}, "ENU origin of GPS fixes");
		v.real(
			"origin_latitude_deg", origin_latitude_deg, -90.0, 90.0,
			"used when origin = fixed");
		v.real(
			"origin_longitude_deg", origin_longitude_deg, -180.0, 180.0,
			"used when origin = fixed");
		v.real(
			"origin_height_m", origin_height_m, -1000.0, 10000.0,
			"used when origin = fixed");
		v.integer(
			"min_fix_quality", min_fix_quality, 0, 9,
			"ignore GGA fixes of lower quality");
		v.text(
			"sensor_label", sensor_label,
			"GPS receiver's sensorLabel (empty: the first one met)");
	}
};

}  // namespace placerec
