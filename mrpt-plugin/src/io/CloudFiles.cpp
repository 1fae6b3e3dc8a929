/* Multi-sensor place recognition (placerec). */
#include <mrpt/system/filesystem.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>
#include <placerec/io/KittiFiles.h>

#include <algorithm>

namespace placerec
{
LidarCloud readCloudFile(const std::string& path)
{
	if (!mrpt::system::fileExists(path))
		throw InputError(path, "point-cloud file does not exist");
	std::string ext = mrpt::system::extractFileExtension(path);
	std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
	if (ext == "bin") return readKittiBin(path);
	if (ext == "pcd") return readPcdFile(path);
	if (ext == "ply") return readPlyFile(path);
	throw InputError(
		path, "unknown point-cloud file type '." + ext +
				  "' (expected .bin (KITTI), .pcd or .ply)");
}

}  // namespace placerec
