/* Multi-sensor place recognition (placerec). */
// PCD files through PCL. The only translation unit that includes PCL, so
// the rest of the library builds without its heavy headers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>

#include "PcdHeaderCheck.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace placerec
{
namespace
{
bool hasField(const pcl::PCLPointCloud2& blob, const char* name)
{
	return std::any_of(blob.fields.begin(), blob.fields.end(), [&](const auto& f) {
		return f.name == name;
	});
}

/** PCL copies points out of the blob trusting its layout: a header that
 * declares no points (PCL then indexes an empty vector), fields outside a
 * point, or less data than the points need (found by fuzzing) would read
 * outside memory. */
void checkLayout(const std::string& path, const pcl::PCLPointCloud2& blob, const char* format)
{
	const uint64_t points = uint64_t(blob.width) * blob.height;
	for (const auto& f : blob.fields)
	{
		const uint64_t size = uint64_t(pcl::getFieldSize(f.datatype)) * std::max<uint32_t>(1, f.count);
		if (size == 0 || uint64_t(f.offset) + size > blob.point_step)
			throw InputError(path, std::string(format) + " field '" + f.name + "' lies outside its point (offset " +
									   std::to_string(f.offset) + ", point size " + std::to_string(blob.point_step) + ")");
	}
	if (points > 0 && uint64_t(blob.data.size()) < points * blob.point_step)
		throw InputError(path, std::string(format) + " file holds less data than its " + std::to_string(points) +
								   " points need");
}

/** Whether a PCL reader call returned success. PCL reports most bad input
 * by its return value but lets some through as standard exceptions (a PCD
 * `DATA` line without its type indexes a missing word), whose texts mean
 * nothing to a user: both become one refusal naming the file. */
template <class Call>
bool pclSucceeds(Call call)
{
	try
	{
		return call() >= 0;
	}
	catch (const std::exception&)
	{
		return false;
	}
}

LidarCloud fromBlob(const std::string& path, const pcl::PCLPointCloud2& blob, const char* format)
{
	checkLayout(path, blob, format);
	LidarCloud cloud;
	if (uint64_t(blob.width) * blob.height == 0) return cloud;
	const bool with_intensity = hasField(blob, "intensity");
	if (with_intensity)
	{
		pcl::PointCloud<pcl::PointXYZI> pc;
		pcl::fromPCLPointCloud2(blob, pc);
		cloud.reserve(pc.size(), true, false);
		for (const auto& p : pc.points)
		{
			cloud.points_sensor.emplace_back(p.x, p.y, p.z);
			cloud.intensity.push_back(p.intensity);
		}
	}
	else
	{
		pcl::PointCloud<pcl::PointXYZ> pc;
		pcl::fromPCLPointCloud2(blob, pc);
		cloud.reserve(pc.size(), false, false);
		for (const auto& p : pc.points) cloud.points_sensor.emplace_back(p.x, p.y, p.z);
	}
	return cloud;
}
}  // namespace

LidarCloud readPcdFile(const std::string& path)
{
	checkPcdHeader(path);
	pcl::PCDReader reader;
	pcl::PCLPointCloud2 header;
	Eigen::Vector4f origin;
	Eigen::Quaternionf orientation;
	int version = 0, data_type = 0;
	unsigned int data_idx = 0;
	if (!pclSucceeds([&] { return reader.readHeader(path, header, origin, orientation, version, data_type, data_idx); }))
		throw InputError(path, "not a readable PCD file (bad header)");
	if (!hasField(header, "x") || !hasField(header, "y") || !hasField(header, "z"))
		throw InputError(path, "PCD file has no x, y, z fields");
	const size_t declared = size_t(header.width) * header.height;

	pcl::PCLPointCloud2 blob;
	if (!pclSucceeds([&] { return reader.read(path, blob, origin, orientation, version); }))
		throw InputError(
			path, "PCD data cannot be read: the file is truncated or corrupt (its header declares " +
					  std::to_string(declared) + " points)");
	const size_t got = size_t(blob.width) * blob.height;
	const size_t bytes = blob.data.size();
	if (got != declared || bytes < declared * blob.point_step)
		throw InputError(
			path, "PCD file holds fewer points than its header declares (" +
					  std::to_string(std::min(got, bytes / std::max(1u, blob.point_step))) +
					  " of " + std::to_string(declared) + ")");
	return fromBlob(path, blob, "PCD");
}

}  // namespace placerec
