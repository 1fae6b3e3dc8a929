/* Multi-sensor place recognition (placerec). */
#include <mrpt/core/format.h>
#include <mrpt/img/CImage.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/system/filesystem.h>
#include <mrpt/vision/CStereoRectifyMap.h>
#include <placerec/io/DeserialisedFlag.h>
#include <placerec/io/InputError.h>
#include <placerec/io/StereoAdaptor.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace placerec
{
namespace
{
/** A stereo rig's shortest credible baseline (1 mm). */
constexpr double kMinBaselineM = 1e-3;

/** The pixels of an image, from memory or from its external file. */
cv::Mat pixelsOf(const mrpt::img::CImage& img, const std::string& source, const char* which)
{
	if (img.isExternallyStored())
	{
		std::string path;
		img.getExternalStorageFileAbsolutePath(path);
		if (!mrpt::system::fileExists(path))
			throw InputError(
				path, std::string("the ") + which +
						  " image of a stereo pair in " + source +
						  " does not exist");
		cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
		if (m.empty())
			throw InputError(
				path, std::string("the ") + which +
						  " image does not decode as an image");
		return m;
	}
	if (img.isEmpty())
		throw InputError(source, std::string("a stereo pair has an empty ") + which + " image");
	return img.asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
}

bool nearlyZero(const std::array<double, 8>& d)
{
	for (double v : d)
		if (std::abs(v) > 1e-9) return false;
	return true;
}

cv::Mat grey(const cv::Mat& m)
{
	cv::Mat g = m;
	if (m.channels() == 3) cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
	if (m.channels() == 4) cv::cvtColor(m, g, cv::COLOR_BGRA2GRAY);
	if (g.depth() != CV_8U) g.convertTo(g, CV_8U, g.depth() == CV_16U ? 1.0 / 256 : 1.0);
	return g;
}
}  // namespace

bool isRectifiedPair(const mrpt::obs::CObservationStereoImages& obs)
{
	const auto& l = obs.leftCamera;
	const auto& r = obs.rightCamera;
	if (!nearlyZero(l.dist) || !nearlyZero(r.dist)) return false;
	const double eps = 1e-6;
	if (std::abs(l.fx() - r.fx()) > eps || std::abs(l.fy() - r.fy()) > eps ||
		std::abs(l.cx() - r.cx()) > eps || std::abs(l.cy() - r.cy()) > eps)
		return false;
	const auto& q = obs.rightCameraPose.quat();
	const bool no_rotation = std::abs(std::abs(q.r()) - 1.0) < 1e-9;
	const auto& p = obs.rightCameraPose;
	return no_rotation && std::abs(p.y()) < 1e-6 && std::abs(p.z()) < 1e-6;
}

StereoPair stereoPairFromObservation(
	const mrpt::obs::CObservationStereoImages& obs,
	const StereoReadingOptions& options, const std::string& source)
{
	if (!deserialisedFlag(obs.hasImageRight, source, "hasImageRight"))
		throw InputError(source, "stereo observation '" + obs.sensorLabel + "' has no right image");

	StereoPair pair;
	pair.left = pixelsOf(obs.imageLeft, source, "left");
	pair.right = pixelsOf(obs.imageRight, source, "right");
	if (pair.left.size() != pair.right.size())
		throw InputError(
			source, "stereo pair '" + obs.sensorLabel + "' has images of unequal size (left " +
						std::to_string(pair.left.cols) + "x" + std::to_string(pair.left.rows) +
						", right " + std::to_string(pair.right.cols) + "x" +
						std::to_string(pair.right.rows) + ")");

	// MRPT's rightCameraPose is the right camera in the left camera's
	// frame: x is the baseline, positive. Zero gives no depth at all; a
	// negative x means swapped images or a pose given the other way round,
	// and either would turn every disparity into a wrong depth.
	const double right_x = obs.rightCameraPose.x();
	if (!(right_x >= kMinBaselineM))
		throw InputError(
			source, "stereo pair '" + obs.sensorLabel + "' has a baseline of " + mrpt::format("%g", right_x) +
						" m (its right camera's x in the left camera's frame): it must be at least " +
						mrpt::format("%g", kMinBaselineM) +
						" m, the right camera to the right of the left one (swapped images, or the pose inverted?)");

	mrpt::poses::CPose3D left_pose(obs.cameraPose);
	pair.timestamp_s = mrpt::Clock::toDouble(obs.timestamp);
	pair.sensor_label = obs.sensorLabel;

	if (isRectifiedPair(obs))
	{
		const auto& c = obs.leftCamera;
		pair.fx = c.fx();
		pair.fy = c.fy();
		pair.cx = c.cx();
		pair.cy = c.cy();
		pair.baseline_m = std::abs(obs.rightCameraPose.x());
	}
	else
	{
		if (!options.rectify_unrectified)
			throw InputError(
				source, "stereo pair '" + obs.sensorLabel +
							"' is not rectified and stereo_reading.rectify_unrectified is false");
		mrpt::obs::CObservationStereoImages copy;
		copy.leftCamera = obs.leftCamera;
		copy.rightCamera = obs.rightCamera;
		copy.rightCameraPose = obs.rightCameraPose;
		copy.cameraPose = obs.cameraPose;
		copy.hasImageRight = true;
		copy.imageLeft = mrpt::img::CImage(pair.left, mrpt::img::DEEP_COPY);
		copy.imageRight = mrpt::img::CImage(pair.right, mrpt::img::DEEP_COPY);
		// Calibration resolution must match the images for the maps.
		copy.leftCamera.ncols = copy.rightCamera.ncols = pair.left.cols;
		copy.leftCamera.nrows = copy.rightCamera.nrows = pair.left.rows;

		mrpt::vision::CStereoRectifyMap rectifier;
		rectifier.setAlpha(options.rectify_alpha);
		rectifier.setFromCamParams(copy);
		rectifier.rectify(copy, false);
		pair.left = copy.imageLeft.asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
		pair.right = copy.imageRight.asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
		const auto& rect = rectifier.getRectifiedImageParams();
		pair.fx = rect.leftCamera.fx();
		pair.fy = rect.leftCamera.fy();
		pair.cx = rect.leftCamera.cx();
		pair.cy = rect.leftCamera.cy();
		pair.baseline_m = std::abs(rect.rightCameraPose.x);
		// The rectified left camera is rotated with respect to the original.
		left_pose = left_pose + mrpt::poses::CPose3D(rectifier.getLeftCameraRot());
		pair.rectified_here = true;
	}
	pair.left_camera_pose_on_vehicle = left_pose.asTPose();
	if (options.to_grayscale)
	{
		pair.left = grey(pair.left);
		pair.right = grey(pair.right);
	}
	return pair;
}

}  // namespace placerec
