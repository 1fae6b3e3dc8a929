/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>

#include <string>

namespace placerec
{
/** Reads a point-cloud file by its extension: KITTI `.bin`, `.pcd` (ASCII or
 * binary) or `.ply` (PCD through PCL, PLY by PlyCloudFile.cpp). Intensity is kept when the file
 * has an `intensity` field. Throws InputError naming the file when it is
 * missing, of an unknown type, malformed, or holds fewer points than its
 * header declares. */
LidarCloud readCloudFile(const std::string& path);

/** The PCD reader (PclCloudFiles.cpp, the only file that includes PCL) and
 * the PLY reader (PlyCloudFile.cpp: ASCII and binary of either byte order,
 * the vertex element's x, y, z and intensity). */
LidarCloud readPcdFile(const std::string& path);
LidarCloud readPlyFile(const std::string& path);

}  // namespace placerec
