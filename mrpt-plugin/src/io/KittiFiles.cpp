/* Multi-sensor place recognition (placerec). */
#include <mrpt/core/format.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/KittiFiles.h>

#include <Eigen/LU>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace placerec
{
namespace
{
std::ifstream openOrThrow(const std::string& path, const char* what)
{
	std::ifstream f(path, std::ios::binary);
	if (!f) throw InputError(path, std::string("cannot open ") + what);
	return f;
}

Eigen::Matrix4d homogeneous(const Eigen::Matrix<double, 3, 4>& m)
{
	Eigen::Matrix4d h = Eigen::Matrix4d::Identity();
	h.topRows<3>() = m;
	return h;
}

/** Parses 12 numbers; false if the text holds anything else. */
bool parse3x4(const std::string& text, Eigen::Matrix<double, 3, 4>& m)
{
	std::istringstream ss(text);
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			if (!(ss >> m(r, c))) return false;
	std::string extra;
	return !(ss >> extra);
}
}  // namespace

LidarCloud readKittiBin(const std::string& path)
{
	auto f = openOrThrow(path, "the KITTI scan (.bin)");
	f.seekg(0, std::ios::end);
	const std::streamoff bytes = f.tellg();
	f.seekg(0);
	if (bytes <= 0) throw InputError(path, "KITTI scan is empty");
	if (bytes % 16 != 0)
		throw InputError(
			path, mrpt::format(
					  "KITTI scan size %lld bytes is not a multiple of 16 (x y z "
					  "reflectance as float32): truncated or not a KITTI .bin",
					  static_cast<long long>(bytes)));
	std::vector<float> raw(bytes / sizeof(float));
	if (!f.read(reinterpret_cast<char*>(raw.data()), bytes))
		throw InputError(path, "read error");

	LidarCloud cloud;
	const size_t n = raw.size() / 4;
	cloud.reserve(n, true, false);
	for (size_t i = 0; i < n; i++)
	{
		cloud.points_sensor.emplace_back(raw[4 * i], raw[4 * i + 1], raw[4 * i + 2]);
		cloud.intensity.push_back(raw[4 * i + 3]);
	}
	return cloud;
}

void writeKittiBin(const std::string& path, const LidarCloud& cloud)
{
	AtomicOutputFile out(path);
	{
		std::ofstream f(out.temporaryPath(), std::ios::binary);
		for (size_t i = 0; i < cloud.size(); i++)
		{
			const auto& p = cloud.points_sensor[i];
			const float rec[4] = {
				p.x(), p.y(), p.z(), cloud.hasIntensity() ? cloud.intensity[i] : 0.f};
			f.write(reinterpret_cast<const char*>(rec), sizeof(rec));
		}
		f.flush();
		if (!f) throwWriteFailed(path);
	}
	out.commit();
}

KittiCalibration readKittiCalibration(const std::string& path)
{
	auto f = openOrThrow(path, "the KITTI calibration (calib.txt)");
	std::map<std::string, std::string> entries;
	std::string line;
	while (std::getline(f, line))
	{
		const auto colon = line.find(':');
		if (colon == std::string::npos) continue;
		entries[line.substr(0, colon)] = line.substr(colon + 1);
	}
	KittiCalibration calib;
	auto get = [&](const std::string& key, Eigen::Matrix<double, 3, 4>& m) {
		const auto it = entries.find(key);
		if (it == entries.end())
			throw InputError(path, "calibration has no '" + key + ":' line");
		if (!parse3x4(it->second, m))
			throw InputError(path, "calibration '" + key + ":' does not hold 12 numbers");
	};
	for (int i = 0; i < 4; i++) get("P" + std::to_string(i), calib.P[i]);
	Eigen::Matrix<double, 3, 4> tr;
	get("Tr", tr);
	calib.T_cam0_velo = homogeneous(tr);
	return calib;
}

std::vector<double> readKittiTimes(const std::string& path)
{
	auto f = openOrThrow(path, "the KITTI timestamps (times.txt)");
	std::vector<double> times;
	std::string line;
	for (int line_no = 1; std::getline(f, line); line_no++)
	{
		if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
		std::istringstream ss(line);
		double t;
		if (!(ss >> t))
			throw InputError(path, mrpt::format("line %d is not a timestamp", line_no));
		times.push_back(t);
	}
	return times;
}

std::vector<Eigen::Matrix4d> readKittiPoses(const std::string& path)
{
	auto f = openOrThrow(path, "the KITTI poses file");
	std::vector<Eigen::Matrix4d> poses;
	std::string line;
	for (int line_no = 1; std::getline(f, line); line_no++)
	{
		if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
		Eigen::Matrix<double, 3, 4> m;
		if (!parse3x4(line, m))
			throw InputError(path, mrpt::format("line %d does not hold 12 numbers", line_no));
		poses.push_back(homogeneous(m));
	}
	return poses;
}

Eigen::Matrix4d kittiVelodynePose(
	const Eigen::Matrix4d& cam0_pose, const KittiCalibration& calibration)
{
	return calibration.T_cam0_velo.inverse() * cam0_pose * calibration.T_cam0_velo;
}

}  // namespace placerec
