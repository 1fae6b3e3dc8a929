/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/SensorRig.h>

#include <cmath>
#include <stdexcept>

namespace placerec::sim
{
const char* sensorRigName(SensorRig rig)
{
	switch (rig)
	{
		case SensorRig::Reference: return "reference";
		case SensorRig::Kitti: return "kitti";
	}
	return "unknown";
}

SensorRig parseSensorRig(const std::string& name)
{
	if (name == "reference") return SensorRig::Reference;
	if (name == "kitti") return SensorRig::Kitti;
	throw std::invalid_argument("unknown sensor rig '" + name + "' (valid: reference, kitti)");
}

RigSensors sensorsOf(SensorRig rig)
{
	RigSensors s;
	if (rig == SensorRig::Reference) return s;
	// KITTI odometry calibration (sequence 00, tests/data/kitti00/calib.txt):
	// P0 fx = 718.856 px over 1241 columns; P1's -386.1448 px / fx = 0.5372 m
	// baseline; Tr puts the Velodyne 0.29 m behind, 0.05 m above and 0.01 m
	// left of the left camera, which is 1.65 m above the road.
	constexpr double kFxPx = 718.856;
	s.camera.width = 1241;
	s.camera.height = 376;
	s.camera.horizontal_fov_deg = 2 * std::atan((1241 / 2.0) / kFxPx) * 180 / M_PI;
	s.camera.baseline_m = 386.1448 / kFxPx;
	s.camera.mount_x_m = 0.49;
	s.camera.mount_y_m = 0.0;
	s.camera.mount_z_m = 1.65;
	s.lidar.model = "hdl64e";
	// 2,000 columns: KITTI 00's sweeps hold 121,600 - 123,000 points, the
	// first sweeps of six simulated towns 119,600 - 120,200 (0.17 degrees:
	// 126,700 - 127,300).
	s.lidar.azimuth_resolution_deg = 0.18;
	s.lidar.mount_x_m = 0.2;
	s.lidar.mount_z_m = 1.73;
	// A VW Passat estate (4.77 x 1.82 m) below its waistline: the roof
	// under the Velodyne's rack curves away, and KITTI's lowest beams reach
	// the road 3.2 - 4.7 m out all round (sweep 94), fewest behind.
	s.lidar.body_rear_m = -2.6;
	s.lidar.body_front_m = 1.9;
	s.lidar.body_half_width_m = 0.91;
	s.lidar.body_height_m = 0.9;
	s.rate_hz = 10;
	return s;
}

}  // namespace placerec::sim
