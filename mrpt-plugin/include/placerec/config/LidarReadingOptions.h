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
	/** The local map a sweep's descriptors see (NeighbourSweeps.h): the
	 * sweeps this many sweeps before and after it (0: the sweep alone),
	 * every `local_map_stride`-th sweep, placed by the drive's odometry.
	 * One sweep lives in the lane driven; a revisit in the other lane sees
	 * the same roadside from 3 - 6 m away, and the neighbours fill in what
	 * each lane's sweep misses. Frames are handed on that many sweeps late. */
	int local_map_sweeps = 1;
	int local_map_stride = 1;
	/** A neighbour further in time from the sweep is left out. */
	double local_map_max_gap_s = 3.0;
	/** Each neighbour's odometry placement refined by ICP of the two sweeps:
	 * planar odometry knows nothing of slopes, and a 2 degree pitch puts a
	 * point 20 m out 0.7 m off. A neighbour ICP cannot align (overlap under
	 * 0.3, or more than 2 m or 5 degrees from odometry) is left out. */
	bool local_map_icp = true;
	/** Take the vehicle's motion out of each sweep whose observation says
	 * how long it took (a rotating scan's sweepDuration): at 10 m/s a sweep
	 * of 0.1 s is smeared over a metre, and a revisit driven the other way
	 * is smeared the other way. Needs the drive's odometry; a sweep it does
	 * not cover is used as it is (SweepDeskewQueue.h). */
	bool deskew = true;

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
		v.integer("local_map_sweeps", local_map_sweeps, 0, 20, "sweeps each side, 0: off");
		v.integer("local_map_stride", local_map_stride, 1, 100, "sweeps");
		v.real("local_map_max_gap_s", local_map_max_gap_s, 0.0, 1000.0, "seconds");
		v.flag("local_map_icp", local_map_icp, "refine the neighbours' placement by ICP");
		v.flag("deskew", deskew, "take the vehicle's motion out of each sweep by odometry");
	}
};

}  // namespace placerec
