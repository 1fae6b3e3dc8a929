/* Multi-sensor place recognition (placerec). */
// PCD files through PCL. The only translation unit that includes PCL, so
// the rest of the library builds without its heavy headers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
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

/** A PCD header value PCL reads as a count or a size: a whole number from
 * 0 to `most`, or the file is refused (PCL reads "-1" into an unsigned
 * width as 4294967295, and a negative field size into a huge point step). */
long double pcdWholeNumber(const std::string& path, const std::string& keyword, const std::string& token,
						   long double most)
{
	const bool digits = !token.empty() && std::all_of(token.begin(), token.end(), [](char c) {
		return c >= '0' && c <= '9';
	});
	const long double v = digits ? std::strtold(token.c_str(), nullptr) : -1;
	if (!digits || v > most)
		throw InputError(path, "PCD header's " + keyword + " value '" + token.substr(0, 32) +
								   "' is not a whole number from 0 to " +
								   std::to_string((unsigned long long)(most)));
	return v;
}

/** PCD: the points PCL allocates for, times the widest point it can compute.
 *
 * Modelled on PCL's own header loop rather than on the format's grammar,
 * because PCL allocates while it reads (found by fuzzing: `SIZE0 1 0 5...`
 * is a SIZE line to PCL, which matches keywords by their first letters, and
 * its overflowing size made PCL's readHeader allocate 12.9 GB): every line
 * whose first word starts with a keyword counts, DATA does not end the
 * header (PCL reads on until a line it does not know), and the point step
 * taken is the largest any stage of the header gives. */
void checkPcdHeader(const std::string& path)
{
	constexpr long double kMostPoints = 4294967295.0L;	// PCL's width and height are 32-bit
	constexpr long double kMostFieldBytes = 8, kMostCount = 1u << 24;
	constexpr size_t kMostHeaderBytes = size_t(16) << 20;
	const auto starts = [](const std::string& word, const char* keyword) {
		return word.rfind(keyword, 0) == 0;
	};

	std::ifstream in(path, std::ios::binary);
	long double width = 0, height = 1, points = 0, widest_point = 0;
	std::vector<long double> sizes;
	size_t read = 0;
	for (std::string line; std::getline(in, line);)
	{
		if ((read += line.size() + 1) > kMostHeaderBytes)
			throw InputError(path, "PCD header longer than 16 MB (not a PCD file?)");
		if (line.empty()) continue;
		std::istringstream words(line);
		std::vector<std::string> w;
		for (std::string t; words >> t;) w.push_back(t);
		if (w.empty()) break;
		const std::string& key = w[0];
		if (key[0] == '#' || starts(key, "VERSION") || starts(key, "TYPE") || starts(key, "VIEWPOINT") ||
			starts(key, "DATA"))
			continue;
		if (starts(key, "FIELDS") || starts(key, "COLUMNS"))
			widest_point = std::max(widest_point, 4.0L * (w.size() - 1));  // PCL's default: 4-byte floats
		else if (starts(key, "SIZE"))
		{
			sizes.clear();
			for (size_t k = 1; k < w.size(); k++)
				sizes.push_back(pcdWholeNumber(path, "SIZE", w[k], kMostFieldBytes));
			long double step = 0;
			for (const long double s : sizes) step += s;
			widest_point = std::max(widest_point, step);
		}
		else if (starts(key, "COUNT"))
		{
			long double step = 0;
			for (size_t k = 1; k < w.size(); k++)
				step += pcdWholeNumber(path, "COUNT", w[k], kMostCount) *
						(k - 1 < sizes.size() ? sizes[k - 1] : kMostFieldBytes);
			widest_point = std::max(widest_point, step);
		}
		else if (starts(key, "WIDTH") && w.size() > 1)
			width = std::max(width, pcdWholeNumber(path, "WIDTH", w[1], kMostPoints));
		else if (starts(key, "HEIGHT") && w.size() > 1)
			height = std::max(height, pcdWholeNumber(path, "HEIGHT", w[1], kMostPoints));
		else if (starts(key, "POINTS") && w.size() > 1)
			points = std::max(points, pcdWholeNumber(path, "POINTS", w[1], kMostPoints));
		else if (!starts(key, "WIDTH") && !starts(key, "HEIGHT") && !starts(key, "POINTS"))
			break;	// PCL's header ends at the first line it does not know
	}
	checkDeclaredData(path, "PCD", std::max(width * height, points) * std::max(1.0L, widest_point));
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
