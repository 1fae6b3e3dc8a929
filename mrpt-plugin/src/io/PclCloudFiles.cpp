/* Multi-sensor place recognition (placerec). */
// The only translation unit that includes PCL, so the rest of the library
// builds without its heavy headers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>

#include <algorithm>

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

LidarCloud fromBlob(const pcl::PCLPointCloud2& blob)
{
	LidarCloud cloud;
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
	pcl::PCDReader reader;
	pcl::PCLPointCloud2 header;
	Eigen::Vector4f origin;
	Eigen::Quaternionf orientation;
	int version = 0, data_type = 0;
	unsigned int data_idx = 0;
	if (reader.readHeader(path, header, origin, orientation, version, data_type, data_idx) < 0)
		throw InputError(path, "not a readable PCD file (bad header)");
	if (!hasField(header, "x") || !hasField(header, "y") || !hasField(header, "z"))
		throw InputError(path, "PCD file has no x, y, z fields");
	const size_t declared = size_t(header.width) * header.height;

	pcl::PCLPointCloud2 blob;
	if (reader.read(path, blob, origin, orientation, version) < 0)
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
	return fromBlob(blob);
}

LidarCloud readPlyFile(const std::string& path)
{
	pcl::PCLPointCloud2 blob;
	pcl::PLYReader reader;
	if (reader.read(path, blob) < 0)
		throw InputError(path, "not a readable PLY file, or truncated");
	if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
		throw InputError(path, "PLY file has no x, y, z vertex properties");
	return fromBlob(blob);
}

}  // namespace placerec
