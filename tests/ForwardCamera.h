/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocatedFeatures.h>

namespace placerec::test
{
/** The simulator's left camera as verification sees it: 640 x 480, 45
 * degrees across (fx = fy = 772.5 px), 0.5 px keypoints, looking along the
 * vehicle's x (camera z forward, x to the vehicle's right, y down), at
 * `mount` in the vehicle frame. */
inline PinholeCamera forwardCamera(const Eigen::Vector3d& mount = Eigen::Vector3d::Zero())
{
	PinholeCamera cam;
	cam.fx = cam.fy = 772.5;
	cam.cx = 320;
	cam.cy = 240;
	cam.pixel_sigma_px = 0.5;
	cam.T_vehicle_camera << 0, 0, 1, mount.x(), -1, 0, 0, mount.y(), 0, -1, 0, mount.z(), 0, 0, 0, 1;
	return cam;
}
}  // namespace placerec::test
