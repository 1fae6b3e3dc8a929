/* Multi-sensor place recognition (placerec). */
// placerec-rawlog simulate: multi-sensor drives with exact ground truth.
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/sim/DriveSimulator.h>

#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "RawlogTool.h"

namespace placerec::rawlog_tool
{
namespace
{
sim::DriveOptions parse(const CommandLine& cl)
{
	sim::DriveOptions o;
	// `kitti` is the urban world seen by KITTI's sensors at their rate:
	// a profile to the user, a rig to the simulator.
	const std::string profile = cl.required("profile");
	try
	{
		o.profile = profile == "kitti" ? sim::Profile::Urban : sim::parseProfile(profile);
	}
	catch (const std::invalid_argument& e)
	{
		throw UsageError(std::string("--profile: ") + e.what() + "; or kitti (the urban world, KITTI's sensors, 10 Hz)");
	}
	try
	{
		sim::useSensorRig(o, sim::parseSensorRig(cl.get("rig", profile == "kitti" ? "kitti" : "reference")));
	}
	catch (const std::invalid_argument& e)
	{
		throw UsageError(std::string("--rig: ") + e.what());
	}
	const std::string seed = cl.required("seed");
	const auto seed_value = parseCount(seed);
	if (!seed_value) throw UsageError("--seed must be a non-negative integer (got '" + seed + "')");
	o.seed = *seed_value;
	o.out_dir = cl.required("out");
	o.route_length_m = cl.getDouble("length", o.route_length_m);
	o.rate_hz = cl.getDouble("rate", o.rate_hz);
	o.speed_mps = cl.getDouble("speed", o.speed_mps);
	o.max_frames = size_t(cl.getCount("max-frames", 0));  // 0: the whole route
	o.hour = cl.getDouble("hour", o.hour);
	if (cl.has("hours"))
	{
		if (o.profile != sim::Profile::Lighting) throw UsageError("--hours is for --profile lighting (use --hour)");
		for (const std::string& h : splitList(cl.get("hours")))
		{
			try
			{
				o.hours.push_back(std::stod(h));
			}
			catch (const std::exception&)
			{
				throw UsageError("--hours: '" + h + "' is not a number");
			}
		}
	}
	const std::string lidar = cl.get("lidar", o.lidar.model);
	o.with_lidar = lidar != "none";
	if (o.with_lidar) o.lidar.model = lidar;
	o.lidar_format = cl.get("lidar-format", o.lidar_format);
	o.lidar.azimuth_resolution_deg = cl.getDouble("azimuth-resolution", o.lidar.azimuth_resolution_deg);
	o.lidar.max_range_m = cl.getDouble("max-range", o.lidar.max_range_m);
	o.lidar.sweep_duration_s = cl.getDouble("sweep-duration", o.lidar.sweep_duration_s);
	const std::string camera = cl.get("camera", "on");
	if (camera != "on" && camera != "off") throw UsageError("--camera must be on or off");
	o.with_camera = camera == "on";
	if (cl.has("image-size"))
	{
		const std::string s = cl.get("image-size");
		int w = 0, h = 0;
		char x = 0, extra = 0;
		if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x')
			throw UsageError("--image-size must look like 640x480 (got '" + s + "')");
		o.camera.width = w;
		o.camera.height = h;
	}
	o.image_format = cl.get("image-format", o.image_format);
	o.scene.enabled = !cl.has("static-scene");
	o.scene.parking_stay_s = cl.getDouble("parking-stay", o.scene.parking_stay_s);
	o.scene.traffic_headway_s = cl.getDouble("traffic-headway", o.scene.traffic_headway_s);
	o.scene.pedestrian_headway_s = cl.getDouble("pedestrian-headway", o.scene.pedestrian_headway_s);
	return o;
}
}  // namespace

int simulate(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args,
						 {"profile", "rig", "seed", "out", "length", "rate", "speed", "max-frames", "hour", "hours", "lidar",
						  "lidar-format", "azimuth-resolution", "max-range", "sweep-duration", "camera", "image-size", "image-format",
						  "parking-stay", "traffic-headway", "pedestrian-headway"},
						 {"static-scene"});
	const sim::DriveOptions options = parse(cl);
	ProgressBar progress("simulate");
	sim::SimulationResult result;
	try
	{
		// The options are checked before any work; their errors are usage
		// errors.
		result = sim::simulateDrives(options, [&](double f, const std::string& d) { progress.update(f, d); });
	}
	catch (const sim::DriveOptionsError& e)
	{
		throw UsageError(e.what());
	}
	progress.finish();
	out << "route: " << int(result.route_length_m) << " m, " << int(result.route_duration_s) << " s\n";
	for (const auto& r : result.runs)
		out << "wrote " << r.rawlog << ": " << r.frames << " frames; ground truth " << r.ground_truth << "\n";
	out << "wrote " << result.world_json << " and " << result.world_map << "\n";
	return 0;
}

}  // namespace placerec::rawlog_tool
