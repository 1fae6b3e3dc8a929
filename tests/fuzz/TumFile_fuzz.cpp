/* Multi-sensor place recognition (placerec). */
// TUM trajectories (ground truth, --ground-truth, import's poses).
#include <placerec/io/TumFile.h>

#include "FuzzFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	placerec::fuzz::readRefusingCleanly(data, size, "trajectory.txt", [](const std::string& path) {
		const placerec::Trajectory t = placerec::readTumTrajectory(path);
		// What the pipeline does with one next: interpolate it.
		if (!t.empty()) (void)t.interpolate(t.poses().front().timestamp_s + 0.5, 1.0);
	});
	return 0;
}
