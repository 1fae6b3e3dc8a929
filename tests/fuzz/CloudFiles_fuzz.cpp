/* Multi-sensor place recognition (placerec). */
// Point-cloud files for import-clouds: PCD (ascii and binary) and PLY.
#include <placerec/io/CloudFiles.h>

#include "FuzzFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	using namespace placerec;
	fuzz::readRefusingCleanly(data, size, "cloud.pcd", [](const std::string& p) { (void)readCloudFile(p); });
	fuzz::readRefusingCleanly(data, size, "cloud.ply", [](const std::string& p) { (void)readCloudFile(p); });
	return 0;
}
