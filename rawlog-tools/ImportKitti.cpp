/* Multi-sensor place recognition (placerec). */
// placerec-rawlog import-kitti: a KITTI odometry sequence to a rawlog.
#include <mrpt/img/CImage.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DQuat.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/io/InputError.h>
#include <placerec/io/KittiFiles.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/TumFile.h>

#include <Eigen/LU>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <ostream>

#include "RawlogTool.h"

namespace placerec::rawlog_tool
{
namespace fs = std::filesystem;

namespace
{
std::string frameName(size_t k)
{
	char buf[16];
	std::snprintf(buf, sizeof(buf), "%06zu", k);
	return buf;
}

mrpt::poses::CPose3D poseOf(const Eigen::Matrix4d& T)
{
	mrpt::math::CMatrixDouble44 m;
	m.asEigen() = T;
	return mrpt::poses::CPose3D(m);
}

/** The poses file: --poses, else DIR/poses/NN.txt or the single file in
 * DIR/poses/, else KITTI's official layout DIR/../../poses/NN.txt. */
std::string findPosesFile(const fs::path& seq, const CommandLine& cl)
{
	if (cl.has("poses")) return cl.get("poses");
	const std::string nn = fs::weakly_canonical(seq).filename().string();
	for (const fs::path& p : {seq / "poses" / (nn + ".txt"), seq / ".." / ".." / "poses" / (nn + ".txt")})
		if (fs::exists(p)) return p.string();
	if (fs::is_directory(seq / "poses"))
	{
		std::vector<fs::path> txt;
		for (const auto& e : fs::directory_iterator(seq / "poses"))
			if (e.path().extension() == ".txt") txt.push_back(e.path());
		if (txt.size() == 1) return txt.front().string();
	}
	return {};
}

/** Intrinsics K and the camera centre in cam0 coordinates, from a rectified
 * KITTI projection matrix P = K [I | t]. */
void decompose(const Eigen::Matrix<double, 3, 4>& P, Eigen::Matrix3d& K, Eigen::Vector3d& centre_cam0)
{
	K = P.leftCols<3>();
	centre_cam0 = -(K.inverse() * P.col(3));
}

/** A stereo observation of frame k whose images are copied into the
 * rawlog's images folder (MRPT external storage). Checks that both decode
 * and have the same size. */
mrpt::obs::CObservationStereoImages::Ptr stereoObservation(
	const fs::path& seq, size_t k, double t, const KittiCalibration& calib,
	const std::string& images_dir)
{
	const fs::path left = seq / "image_2" / (frameName(k) + ".png");
	const fs::path right = seq / "image_3" / (frameName(k) + ".png");
	cv::Mat l, r;
	for (const auto& [path, img] : {std::pair{left, &l}, std::pair{right, &r}})
	{
		if (!fs::exists(path)) throw InputError(path.string(), "image of frame " + std::to_string(k) + " does not exist");
		*img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
		if (img->empty()) throw InputError(path.string(), "image does not decode (corrupt or not an image)");
	}
	if (l.size() != r.size())
		throw InputError(
			right.string(), "stereo pair of unequal sizes: left " + std::to_string(l.cols) + "x" +
								std::to_string(l.rows) + " (" + left.string() + "), right " +
								std::to_string(r.cols) + "x" + std::to_string(r.rows));

	auto obs = mrpt::obs::CObservationStereoImages::Create();
	obs->sensorLabel = "STEREO";
	obs->timestamp = mrpt::Clock::fromDouble(t);
	const std::string lname = "STEREO_" + frameName(k) + "_left.png";
	const std::string rname = "STEREO_" + frameName(k) + "_right.png";
	fs::copy_file(left, fs::path(images_dir) / lname, fs::copy_options::overwrite_existing);
	fs::copy_file(right, fs::path(images_dir) / rname, fs::copy_options::overwrite_existing);
	obs->imageLeft.setExternalStorage(lname);
	obs->imageRight.setExternalStorage(rname);
	obs->hasImageRight = true;

	Eigen::Matrix3d K2, K3;
	Eigen::Vector3d c2, c3;
	decompose(calib.P[2], K2, c2);
	decompose(calib.P[3], K3, c3);
	for (auto* cam : {&obs->leftCamera, &obs->rightCamera})
	{
		cam->ncols = l.cols;
		cam->nrows = l.rows;
		cam->setIntrinsicParamsFromValues(K2(0, 0), K2(1, 1), K2(0, 2), K2(1, 2));
		cam->dist.fill(0);
	}
	// Rectified KITTI cameras differ by a translation along x only.
	obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(c3.x() - c2.x(), 0, 0, 0, 0, 0));
	Eigen::Matrix4d T_cam0_cam2 = Eigen::Matrix4d::Identity();
	T_cam0_cam2.block<3, 1>(0, 3) = c2;
	obs->cameraPose = mrpt::poses::CPose3DQuat(poseOf(calib.T_cam0_velo.inverse() * T_cam0_cam2));
	return obs;
}
}  // namespace

int importKitti(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args, {"sequence", "out", "frames", "sensors", "poses", "ground-truth"}, {});
	const fs::path seq = cl.required("sequence");
	const std::string out_path = cl.required("out");
	if (!fs::is_directory(seq)) throw InputError(seq.string(), "KITTI sequence folder does not exist");

	bool want_lidar = true, want_stereo = true;
	if (cl.has("sensors"))
	{
		want_lidar = want_stereo = false;
		for (const auto& s : splitList(cl.get("sensors")))
		{
			if (s == "lidar") want_lidar = true;
			else if (s == "stereo") want_stereo = true;
			else throw UsageError("--sensors: unknown sensor '" + s + "' (lidar, stereo)");
		}
	}

	const KittiCalibration calib = readKittiCalibration((seq / "calib.txt").string());
	const std::vector<double> times = readKittiTimes((seq / "times.txt").string());
	const std::string poses_path = findPosesFile(seq, cl);
	std::vector<Eigen::Matrix4d> poses;
	if (!poses_path.empty()) poses = readKittiPoses(poses_path);

	std::vector<size_t> frames;
	if (cl.has("frames"))
	{
		for (const auto& f : splitList(cl.get("frames")))
		{
			char* end = nullptr;
			const long k = std::strtol(f.c_str(), &end, 10);
			if (*end != '\0' || k < 0) throw UsageError("--frames: '" + f + "' is not a frame number");
			frames.push_back(size_t(k));
		}
	}
	else
		for (size_t k = 0; k < times.size(); k++) frames.push_back(k);

	for (size_t k : frames)
	{
		if (k >= times.size())
			throw InputError(
				(seq / "times.txt").string(), "has no timestamp for frame " + std::to_string(k) +
												  " (" + std::to_string(times.size()) + " lines)");
		if (!poses.empty() && k >= poses.size())
			throw InputError(poses_path, "has no pose for frame " + std::to_string(k));
	}

	RawlogWriter writer(out_path);
	const std::string images_dir = want_stereo ? writer.imagesDirectory() : "";
	Trajectory ground_truth;
	size_t points = 0;
	ProgressBar progress("import-kitti");
	for (size_t i = 0; i < frames.size(); i++)
	{
		const size_t k = frames[i];
		if (want_lidar)
		{
			LidarCloud cloud = readKittiBin((seq / "velodyne" / (frameName(k) + ".bin")).string());
			cloud.timestamp_s = times[k];
			cloud.sensor_label = "VELODYNE";
			cloud.lidar_model = "HDL64";
			points += cloud.size();
			writer.write(*pointCloudObservation(cloud));
		}
		if (want_stereo) writer.write(*stereoObservation(seq, k, times[k], calib, images_dir));
		if (!poses.empty()) ground_truth.append(times[k], poseOf(kittiVelodynePose(poses[k], calib)).asTPose());
		progress.update(double(i + 1) / frames.size(), "frame " + std::to_string(k));
	}
	progress.finish();
	writer.close();

	std::string gt_path;
	if (!poses.empty())
	{
		gt_path = cl.get("ground-truth", rawlogStem(out_path) + "_ground_truth.txt");
		writeTumTrajectory(gt_path, ground_truth);
	}
	out << "wrote " << out_path << ": " << frames.size() << " frames";
	if (want_lidar) out << ", " << points << " lidar points";
	if (want_stereo) out << ", stereo pairs in " << images_dir;
	out << "\n";
	if (!gt_path.empty()) out << "wrote " << gt_path << ": ground truth (TUM, Velodyne frame)\n";
	return 0;
}

}  // namespace placerec::rawlog_tool
