/* Multi-sensor place recognition (placerec). */
// KITTI odometry files: calib.txt, times.txt, poses/NN.txt and velodyne
// .bin scans, each reader given the same bytes.
#include <placerec/io/KittiFiles.h>

#include "FuzzFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	using namespace placerec;
	fuzz::readRefusingCleanly(data, size, "calib.txt", [](const std::string& p) { (void)readKittiCalibration(p); });
	fuzz::readRefusingCleanly(data, size, "times.txt", [](const std::string& p) { (void)readKittiTimes(p); });
	fuzz::readRefusingCleanly(data, size, "00.txt", [](const std::string& p) { (void)readKittiPoses(p); });
	fuzz::readRefusingCleanly(data, size, "000000.bin", [](const std::string& p) { (void)readKittiBin(p); });
	return 0;
}
