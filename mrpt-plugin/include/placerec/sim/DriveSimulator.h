/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/SceneChanges.h>
#include <placerec/sim/SensorRig.h>
#include <placerec/sim/StereoRenderer.h>
#include <placerec/sim/World.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace placerec::sim
{
/** Everything `placerec-rawlog simulate` can be told. */
struct DriveOptions
{
	Profile profile = Profile::Urban;
	uint64_t seed = 1;
	std::string out_dir;
	double route_length_m = 3000;
	/** Frames (lidar sweep + stereo pair) per second. */
	double rate_hz = 2;
	/** Cruising speed; 0: the profile's (8 m/s urban, 11 m/s rural). */
	double speed_mps = 0;
	/** Stop after this many frames (0: drive the whole route). */
	size_t max_frames = 0;

	/** The rig `lidar`, `camera` and `rate_hz` were set from (useSensorRig;
	 * recorded in world.json). */
	SensorRig rig = SensorRig::Reference;

	bool with_lidar = true;
	LidarSimOptions lidar;
	/** "rotating" (CObservationRotatingScan) or "pointcloud". */
	std::string lidar_format = "rotating";

	bool with_camera = true;
	StereoRigOptions camera;
	/** "png" (lossless) or "jpg" (quality 85, about a seventh of the size). */
	std::string image_format = "png";

	/** Parked cars that come and go, traffic and pedestrians. */
	SceneChangeOptions scene;

	/** Time of day of the urban and rural drives. */
	double hour = 12;
	/** Times of day of the lighting profile's runs (default 09:00 to 21:00
	 * every hour). */
	std::vector<double> hours;

	double odometry_rate_hz = 10, gps_rate_hz = 1;
	/** GPS white noise and the standard deviation of its slowly wandering
	 * bias, metres (horizontal; vertical is twice as bad). */
	double gps_noise_m = 1.0, gps_bias_m = 1.5;
	/** Geodetic origin of the world frame (CFB Suffield, Alberta, where
	 * the reference system was tested). */
	double origin_latitude_deg = 50.2667, origin_longitude_deg = -111.1667, origin_height_m = 750;
};

/** Sets `lidar`, `camera` and `rate_hz` to the rig's (sensorsOf), and
 * `rig`; options set after it refine the rig. */
void useSensorRig(DriveOptions& options, SensorRig rig);

/** An option the simulator cannot work with; the message says which and
 * why. */
class DriveOptionsError : public std::invalid_argument
{
   public:
	using std::invalid_argument::invalid_argument;
};

/** Checks every option before any work starts: unknown profile or model,
 * non-positive rates, unwritable output folder... Throws DriveOptionsError
 * saying what is wrong. Creates out_dir. */
void validateDriveOptions(const DriveOptions& options);

/** Where a run at `hour` is written: out_dir for the urban and rural
 * profiles, out_dir/hour_HH (hour_HH_MM between hours) for the lighting
 * profile's runs. */
std::string runFolder(const DriveOptions& options, double hour);

/** One rawlog written: a drive at one time of day. */
struct DriveRun
{
	double hour = 12;
	std::string rawlog, ground_truth;
	size_t frames = 0;
};

struct SimulationResult
{
	std::vector<DriveRun> runs;
	std::string world_json;
	/** Plan view of the world and the route (writeWorldMap). */
	std::string world_map;
	double route_length_m = 0, route_duration_s = 0;
};

/** Generates the world, drives the route and writes, per run,
 * `drive.rawlog` (observations-only, gz; images in `drive_Images/`) and
 * `ground_truth.txt` (TUM, T_world_vehicle), in `out_dir` for the urban and
 * rural profiles and in `out_dir/hour_HH/` (`hour_HH_MM/` between hours)
 * for each time of the lighting profile; then `out_dir/world.json` and
 * `out_dir/world.png` (a plan view). Each rawlog appears under its final
 * name only when complete. Same options, same bytes. Validates the options
 * first (validateDriveOptions). */
SimulationResult simulateDrives(
	const DriveOptions& options,
	const std::function<void(double fraction, const std::string& detail)>& progress = {});

}  // namespace placerec::sim
