/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

#include <string>

namespace placerec
{
/** How the two streams' verified loops become the loops handed to SLAM
 * (the paper's section III-C). */
struct LoopDetectionOptions : public OptionsBase<LoopDetectionOptions>
{
	static constexpr const char* kSection = "loop_detection";

	/** or: a loop when either stream verifies one (where both do, the more
	 * probable one's transform); and: only when both verify a loop to the
	 * same place; video / lidar: that stream alone. */
	std::string fusion = "or";
	/** AND: the two streams' match frames may differ by this many frames
	 * (consecutive frames show the same place). */
	int and_frame_tolerance = 3;
	/** Run the two streams' features of a frame on two threads. */
	bool parallel_streams = true;
	/** Odometry gate: where both frames have an odometry pose, a loop is
	 * rejected when its transform and the odometry's relative pose differ
	 * by more than odometry_gate_m plus odometry_gate_per_m of the distance
	 * driven between the two frames (odometry drifts, but not that much: a
	 * place that merely looks like one 80 m away is refused). 0 and 0: off. */
	double odometry_gate_m = 5.0;
	double odometry_gate_per_m = 0.03;
	/** ... or whose rotation differs from the odometry's by more than this
	 * (a place seen the other way round is not the same place seen this way:
	 * symmetric streets fool the features, not a gyro). 180: off. */
	double odometry_gate_deg = 30.0;

	template <class V>
	void visitFields(V& v)
	{
		v.choice("fusion", fusion, {"or", "and", "video", "lidar"}, "how streams combine");
		v.integer("and_frame_tolerance", and_frame_tolerance, 0, 1000, "frames");
		v.flag("parallel_streams", parallel_streams, "one thread per stream");
		v.real("odometry_gate_m", odometry_gate_m, 0.0, 1e6, "metres");
		v.real("odometry_gate_per_m", odometry_gate_per_m, 0.0, 10.0, "of the distance driven");
		v.real("odometry_gate_deg", odometry_gate_deg, 0.0, 180.0, "degrees");
	}
};

}  // namespace placerec
