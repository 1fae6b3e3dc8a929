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

	template <class V>
	void visitFields(V& v)
	{
		v.choice("fusion", fusion, {"or", "and", "video", "lidar"}, "how streams combine");
		v.integer("and_frame_tolerance", and_frame_tolerance, 0, 1000, "frames");
		v.flag("parallel_streams", parallel_streams, "one thread per stream");
	}
};

}  // namespace placerec
