/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/img/TCamera.h>
#include <mrpt/math/TPose3D.h>
#include <placerec/sim/Daylight.h>
#include <placerec/sim/World.h>

#include <memory>

namespace cv
{
class Mat;
}

namespace placerec::sim
{
/** A forward-looking stereo camera like the Bumblebee XB3's outer pair:
 * 45 degrees horizontal field of view, 24 cm baseline, square pixels, no
 * distortion (the images are what a rectified pair looks like). */
struct StereoRigOptions
{
	int width = 640, height = 480;
	double horizontal_fov_deg = 45;
	double baseline_m = 0.24;
	/** Left camera on the vehicle: forward, left, up (metres). */
	double mount_x_m = 1.2, mount_y_m = 0.12, mount_z_m = 1.7;
};

/** The exact intrinsics of both cameras of a rig: fx = fy from the
 * horizontal field of view, principal point at the image centre, no
 * distortion. */
mrpt::img::TCamera stereoIntrinsics(const StereoRigOptions& rig);

/** Renders the left and right images of a World off-screen with MRPT's
 * CFBORender (EGL), lit by a Daylight, then passed through the camera model
 * (exposeImage). The scene is built once; rendering a frame only moves the
 * camera. Not thread-safe (one EGL context). */
class StereoRenderer
{
   public:
	StereoRenderer(const World& world, const Daylight& light, const StereoRigOptions& rig);
	~StereoRenderer();

	/** BGR images (CV_8UC3) of the camera pair on a vehicle at
	 * `vehicle_pose`; `noise_seed` decides the sensor noise; `transients`
	 * are drawn besides the world (the things there at the frame's time,
	 * SceneChanges::at). */
	void render(const mrpt::math::TPose3D& vehicle_pose, uint64_t noise_seed, cv::Mat& left, cv::Mat& right,
				const Primitives* transients = nullptr);
	/** The scene's radiance, before the camera model: for tests. */
	void renderRadiance(const mrpt::math::TPose3D& camera_pose_world, cv::Mat& image);
	/** Adds a small unlit cube of `colour` at a world point (tests use it
	 * as a marker of known position). */
	void addMarker(const mrpt::math::TPoint3D& centre, double size_m, const Rgb& colour);

	/** The exact intrinsics of both cameras. */
	mrpt::img::TCamera intrinsics() const;
	/** The left camera on the vehicle, in MRPT's camera convention (z
	 * forward, x right, y down). */
	mrpt::math::TPose3D leftCameraOnVehicle() const;
	/** The right camera relative to the left: baseline along the left's x. */
	mrpt::math::TPose3D rightCameraOnLeft() const;

   private:
	struct Impl;
	std::unique_ptr<Impl> m_impl;
};

}  // namespace placerec::sim
