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
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

/** PCL sizes its buffers from a file's header alone (found by fuzzing: a
 * PCD header declaring 12 GB of points made PCL's readHeader allocate
 * them), so the header is read first and must not declare more data than
 * the file could hold: at most 128 times its size (LZF-compressed PCD data
 * expands less than that; text takes two bytes or more a value). */
void checkDeclaredData(const std::string& path, const char* format, long double declared_bytes)
{
	std::error_code ec;
	const auto file_size = std::filesystem::file_size(path, ec);
	if (ec) return;	 // PCL reports the file it cannot read
	const long double most = 128.0L * (long double)(file_size) + 4096.0L;
	if (declared_bytes > most)
		throw InputError(path, std::string(format) + " header declares " + std::to_string((unsigned long long)(std::min(
																			 declared_bytes, 1e19L))) +
								   " bytes of points, more than a " + std::to_string(file_size) +
								   "-byte file can hold (corrupt header?)");
}

/** The header lines of a text-headed file, up to and with the line that
 * starts with `last` (at most 64 KB of header). */
std::vector<std::vector<std::string>> headerLines(const std::string& path, const std::string& last)
{
	std::ifstream in(path, std::ios::binary);
	std::vector<std::vector<std::string>> lines;
	std::string line;
	size_t read = 0;
	while (read < 65536 && std::getline(in, line))
	{
		read += line.size() + 1;
		std::istringstream words(line);
		std::vector<std::string> w;
		for (std::string t; words >> t;) w.push_back(t);
		if (w.empty() || w[0][0] == '#') continue;
		lines.push_back(w);
		if (w[0] == last) break;
	}
	return lines;
}

long double number(const std::string& s)
{
	char* end = nullptr;
	const long double v = std::strtold(s.c_str(), &end);
	return end != s.c_str() && std::isfinite(v) && v > 0 ? v : 0;
}

/** PCD: WIDTH x HEIGHT (or POINTS) points of sum(SIZE x COUNT) bytes. */
void checkPcdHeader(const std::string& path)
{
	long double width = 0, height = 1, points = 0, point_bytes = 0;
	std::vector<long double> sizes, counts;
	for (const auto& w : headerLines(path, "DATA"))
	{
		if (w[0] == "WIDTH" && w.size() > 1) width = number(w[1]);
		else if (w[0] == "HEIGHT" && w.size() > 1) height = number(w[1]);
		else if (w[0] == "POINTS" && w.size() > 1) points = number(w[1]);
		else if (w[0] == "SIZE") for (size_t k = 1; k < w.size(); k++) sizes.push_back(number(w[k]));
		else if (w[0] == "COUNT") for (size_t k = 1; k < w.size(); k++) counts.push_back(number(w[k]));
	}
	for (size_t k = 0; k < sizes.size(); k++) point_bytes += sizes[k] * (k < counts.size() ? counts[k] : 1);
	checkDeclaredData(path, "PCD", std::max(width * height, points) * std::max(1.0L, point_bytes));
}

/** PLY: each element's count times its properties' bytes (8 for lists). */
void checkPlyHeader(const std::string& path)
{
	long double total = 0, count = 0, bytes = 0;
	for (const auto& w : headerLines(path, "end_header"))
	{
		if (w[0] == "element" && w.size() > 2)
		{
			total += count * std::max(1.0L, bytes);
			count = number(w[2]);
			bytes = 0;
		}
		else if (w[0] == "property")
			bytes += (w.size() > 1 && w[1] == "list") ? 8 : 4;
	}
	total += count * std::max(1.0L, bytes);
	checkDeclaredData(path, "PLY", total);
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
	return fromBlob(path, blob, "PCD");
}

LidarCloud readPlyFile(const std::string& path)
{
	checkPlyHeader(path);
	pcl::PCLPointCloud2 blob;
	pcl::PLYReader reader;
	if (reader.read(path, blob) < 0)
		throw InputError(path, "not a readable PLY file, or truncated");
	if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
		throw InputError(path, "PLY file has no x, y, z vertex properties");
	return fromBlob(path, blob, "PLY");
}

}  // namespace placerec
