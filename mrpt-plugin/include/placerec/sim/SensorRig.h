/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/StereoRenderer.h>

#include <string>

namespace placerec::sim
{
/** Which sensors the simulated vehicle carries, and where. */
enum class SensorRig
{
	/** The reference system's: an HDL-64E on a 2 m mast, a 640x480 stereo
	 * pair with a 24 cm baseline and 45 degrees of view, 2 frames a second. */
	Reference,
	/** KITTI's (Geiger, Lenz, Stiller and Urtasun, IJRR 2013; the odometry
	 * sequences' calibration): an HDL-64E 1.73 m above the road with about
	 * 120,000 points a sweep, the rectified 1241x376 grey pair (fx 718.856 px,
	 * so 81.6 degrees of view) 0.54 m apart, 1.65 m up and 0.29 m ahead of
	 * the lidar, the left camera in line with it; 10 frames a second. */
	Kitti
};

const char* sensorRigName(SensorRig rig);
/** Throws std::invalid_argument naming the valid rigs. */
SensorRig parseSensorRig(const std::string& name);

/** What a rig fixes: its sensors' options and its frame rate. */
struct RigSensors
{
	LidarSimOptions lidar;
	StereoRigOptions camera;
	double rate_hz = 2;
};
RigSensors sensorsOf(SensorRig rig);

}  // namespace placerec::sim
