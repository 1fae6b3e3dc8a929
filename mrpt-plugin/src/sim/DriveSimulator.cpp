/* Multi-sensor place recognition (placerec). */
// The drive: world, route, and the records of every sensor in time order.
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DQuat.h>
#include <mrpt/topography/conversions.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/TumFile.h>
#include <placerec/sim/Daylight.h>
#include <placerec/sim/DriveSimulator.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/WorldMap.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace placerec::sim
{
namespace
{
/** 2026-06-21 00:00:00 UTC: every simulated drive happens on that day, so
 * timestamps (and files) do not depend on when the simulator ran. */
constexpr double kDriveDay = 1782000000.0;
/** The GPS antenna on the vehicle: on the roof, above the lidar mast. */
constexpr double kAntennaHeightM = 2.2;
/** Cars and pedestrians further than this from the camera are left out of
 * its images: a car is a few pixels there. */
constexpr double kCameraSightM = 300;

double cruiseSpeed(const DriveOptions& o)
{
	if (o.speed_mps > 0) return o.speed_mps;
	return profileCruiseSpeed(o.profile);
}

std::vector<double> runHours(const DriveOptions& o)
{
	if (o.profile != Profile::Lighting) return {o.hour};
	if (!o.hours.empty()) return o.hours;
	std::vector<double> h;
	for (int k = 9; k <= 21; k++) h.push_back(k);
	return h;
}

}  // namespace

void useSensorRig(DriveOptions& o, SensorRig rig)
{
	const RigSensors s = sensorsOf(rig);
	o.rig = rig;
	o.lidar = s.lidar;
	o.camera = s.camera;
	o.rate_hz = s.rate_hz;
}

std::string runFolder(const DriveOptions& o, double hour)
{
	if (o.profile != Profile::Lighting) return o.out_dir;
	// hour_09 for 09:00, hour_09_15 for 09:15: distinct times, distinct folders.
	const long minutes = std::lround(hour * 60);
	char name[32];
	if (minutes % 60 == 0)
		std::snprintf(name, sizeof name, "hour_%02ld", minutes / 60);
	else
		std::snprintf(name, sizeof name, "hour_%02ld_%02ld", minutes / 60, minutes % 60);
	return (fs::path(o.out_dir) / name).string();
}

namespace
{
std::string num(double v)
{
	char b[40];
	std::snprintf(b, sizeof b, "%.6f", v);
	return b;
}

/** Odometry as wheel encoders and a yaw-rate sensor give it: the true
 * planar increments with a scale error, a gyro bias and random walk. */
class OdometryModel
{
   public:
	OdometryModel(uint64_t seed) : m_rng(SimRandom::stream(seed, "odometry"))
	{
		m_scale = 1.0 + m_rng.normal(0, 0.01);
		m_yaw_bias = m_rng.normal(0, 0.002);  // rad/s
	}
	mrpt::poses::CPose2D step(const mrpt::math::TPose3D& truth, double dt)
	{
		const mrpt::poses::CPose2D now(truth.x, truth.y, truth.yaw);
		if (m_first)
		{
			m_first = false;
			m_last_truth = now;
			return m_pose;
		}
		const mrpt::poses::CPose2D inc = now - m_last_truth;
		m_last_truth = now;
		const double dist = std::hypot(inc.x(), inc.y());
		const double dphi =
			inc.phi() + m_yaw_bias * dt + m_rng.normal(0, 0.0005 * std::sqrt(std::max(dt, 0.0)) + 0.002 * dist * 0.1);
		m_pose = m_pose + mrpt::poses::CPose2D(inc.x() * m_scale * (1 + m_rng.normal(0, 0.002)),
											   inc.y() * m_scale, dphi);
		return m_pose;
	}

   private:
	SimRandom m_rng;
	double m_scale, m_yaw_bias;
	bool m_first = true;
	mrpt::poses::CPose2D m_last_truth, m_pose;
};

/** GPS fixes: truth plus white noise plus a bias that wanders slowly (the
 * metre-level error of a standalone receiver). */
class GpsModel
{
   public:
	GpsModel(const DriveOptions& o, uint64_t seed) : m_opts(o), m_rng(SimRandom::stream(seed, "gps")) {}
	mrpt::obs::CObservationGPS::Ptr fix(const mrpt::math::TPose3D& truth, double t_abs)
	{
		// First-order Gauss-Markov bias, 60 s correlation time.
		const double a = std::exp(-1.0 / (60.0 * m_opts.gps_rate_hz));
		const double s = m_opts.gps_bias_m * std::sqrt(1 - a * a);
		for (int k = 0; k < 3; k++) m_bias[k] = a * m_bias[k] + m_rng.normal(0, s * (k == 2 ? 2 : 1));
		const mrpt::math::TPoint3D enu(truth.x + m_bias[0] + m_rng.normal(0, m_opts.gps_noise_m),
									   truth.y + m_bias[1] + m_rng.normal(0, m_opts.gps_noise_m),
									   truth.z + kAntennaHeightM + m_bias[2] + m_rng.normal(0, 2 * m_opts.gps_noise_m));
		const mrpt::topography::TGeodeticCoords origin(m_opts.origin_latitude_deg, m_opts.origin_longitude_deg,
													   m_opts.origin_height_m);
		mrpt::topography::TGeocentricCoords ecef;
		mrpt::topography::ENUToGeocentric(enu, origin, ecef, mrpt::topography::TEllipsoid::Ellipsoid_WGS84());
		mrpt::topography::TGeodeticCoords geo;
		mrpt::topography::geocentricToGeodetic(ecef, geo);

		mrpt::obs::gnss::Message_NMEA_GGA gga;
		const double day_s = std::fmod(t_abs, 86400.0);
		gga.fields.UTCTime.hour = uint8_t(day_s / 3600);
		gga.fields.UTCTime.minute = uint8_t(std::fmod(day_s, 3600.0) / 60);
		gga.fields.UTCTime.sec = std::fmod(day_s, 60.0);
		gga.fields.latitude_degrees = geo.lat.decimal_value;
		gga.fields.longitude_degrees = geo.lon.decimal_value;
		gga.fields.altitude_meters = geo.height;
		gga.fields.fix_quality = 1;
		gga.fields.satellitesUsed = 9;
		gga.fields.thereis_HDOP = true;
		gga.fields.HDOP = 1.1f;
		auto obs = mrpt::obs::CObservationGPS::Create();
		obs->sensorLabel = "GPS";
		obs->timestamp = mrpt::Clock::fromDouble(t_abs);
		obs->sensorPose = mrpt::poses::CPose3D(0, 0, kAntennaHeightM, 0, 0, 0);
		obs->setMsg(gga);
		return obs;
	}

   private:
	DriveOptions m_opts;
	SimRandom m_rng;
	double m_bias[3] = {0, 0, 0};
};

/** The frame's sweep at `tf` (route time) as the drive's lidar format
 * records it. A rotating scan is fired over the sweep's duration around
 * `tf` while the vehicle moves, and stamped, as MRPT stamps one, with its
 * first column's instant. A point cloud carries no firing times, so it is
 * written as a driver that compensated the motion would: every column from
 * the pose at `tf`. */
mrpt::obs::CObservation::Ptr lidarObservation(const LidarSimulator& lidar, const Route& route, double tf,
											  uint64_t frame_seed, const Primitives& near, const DriveOptions& o,
											  double t_abs)
{
	if (o.lidar_format == "pointcloud")
	{
		const SimulatedSweep sweep = lidar.sweep(route.poseAt(tf), frame_seed, &near);
		LidarCloud cloud = cloudFromRangeImage(sweep.image, lidar.beams(), o.lidar.min_range_m, o.lidar.max_range_m);
		cloud.timestamp_s = t_abs;
		cloud.sensor_label = "VELODYNE";
		cloud.sensor_pose_on_vehicle = sweep.sensor_on_vehicle;
		cloud.lidar_model = sweep.lidar_model;
		return pointCloudObservation(cloud);
	}
	const SimulatedSweep sweep = lidar.sweep([&](double dt) { return route.poseAtExtended(tf + dt); },
											 o.lidar.sweep_duration_s, frame_seed, &near);
	auto obs = rotatingScanObservation(sweep, o.lidar.min_range_m, o.lidar.max_range_m);
	obs->sensorLabel = "VELODYNE";
	obs->timestamp = mrpt::Clock::fromDouble(t_abs - sweep.duration_s / 2);
	return obs;
}

mrpt::obs::CObservationStereoImages::Ptr stereoObservation(
	StereoRenderer& renderer, const mrpt::math::TPose3D& truth, uint64_t noise_seed, size_t frame,
	const std::string& images_dir, const DriveOptions& o, double t_abs, const Primitives& transients)
{
	cv::Mat left, right;
	renderer.render(truth, noise_seed, left, right, &transients);
	char stem[48];
	std::snprintf(stem, sizeof stem, "STEREO_%06zu", frame);
	const std::string ext = o.image_format == "jpg" ? ".jpg" : ".png";
	const std::string lname = std::string(stem) + "_left" + ext, rname = std::string(stem) + "_right" + ext;
	const std::vector<int> params = o.image_format == "jpg" ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 85}
															: std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 3};
	for (const auto& [name, img] : {std::pair{lname, &left}, std::pair{rname, &right}})
		if (!cv::imwrite((fs::path(images_dir) / name).string(), *img, params))
			throw std::runtime_error("cannot write image " + (fs::path(images_dir) / name).string());

	auto obs = mrpt::obs::CObservationStereoImages::Create();
	obs->sensorLabel = "STEREO";
	obs->timestamp = mrpt::Clock::fromDouble(t_abs);
	obs->imageLeft.setExternalStorage(lname);
	obs->imageRight.setExternalStorage(rname);
	obs->hasImageRight = true;
	obs->leftCamera = renderer.intrinsics();
	obs->rightCamera = renderer.intrinsics();
	obs->cameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(renderer.leftCameraOnVehicle()));
	obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(renderer.rightCameraOnLeft()));
	return obs;
}

/** One rawlog: every record of one drive, in time order. */
DriveRun driveOnce(const World& world, const Route& route, const SceneChanges& changes, const LidarSimulator* lidar,
				   const DriveOptions& o, double hour, size_t run_index, size_t runs,
				   const std::function<void(double, const std::string&)>& progress)
{
	DriveRun run;
	run.hour = hour;
	const fs::path folder = runFolder(o, hour);
	fs::create_directories(folder);
	run.rawlog = (folder / "drive.rawlog").string();
	run.ground_truth = (folder / "ground_truth.txt").string();

	// Each run has its own noise; the world and route are shared.
	const uint64_t run_seed = SimRandom::stream(o.seed, "run", uint64_t(std::lround(hour * 60))).next();
	std::unique_ptr<StereoRenderer> camera;
	if (o.with_camera) camera = std::make_unique<StereoRenderer>(world, daylightAt(hour), o.camera);
	OdometryModel odometry(run_seed);
	GpsModel gps(o, run_seed);

	size_t frames = size_t(std::floor(route.duration() * o.rate_hz)) + 1;
	if (o.max_frames > 0) frames = std::min(frames, o.max_frames);
	const double end_t = (frames - 1) / o.rate_hz;
	const double t0 = kDriveDay + hour * 3600.0;

	// Deflate at its best: a drive's scans are most of its rawlog, and the
	// best level costs about a second per 20 MB, a few percent of the
	// simulation (the sample drive ships within 30 MB).
	RawlogWriter writer(run.rawlog, 9);
	const std::string images_dir = o.with_camera ? writer.imagesDirectory() : "";
	Trajectory truth;
	// Three clocks (frames, odometry, GPS) merged in time order; at equal
	// times odometry first, then GPS, then the sensors.
	size_t next_frame = 0, next_odo = 0, next_gps = 0;
	double last_odo_t = 0;
	while (next_frame < frames)
	{
		const double tf = next_frame / o.rate_hz;
		const double to = next_odo / o.odometry_rate_hz;
		const double tg = next_gps / o.gps_rate_hz;
		if (to <= tf && to <= tg && to <= end_t)
		{
			auto obs = mrpt::obs::CObservationOdometry::Create();
			obs->sensorLabel = "ODOMETRY";
			obs->timestamp = mrpt::Clock::fromDouble(t0 + to);
			obs->odometry = odometry.step(route.poseAt(to), to - last_odo_t);
			last_odo_t = to;
			writer.write(*obs);
			next_odo++;
			continue;
		}
		if (tg <= tf && tg <= end_t)
		{
			writer.write(*gps.fix(route.poseAt(tg), t0 + tg));
			next_gps++;
			continue;
		}
		const mrpt::math::TPose3D pose = route.poseAt(tf);
		truth.append(t0 + tf, pose);
		const uint64_t frame_seed = SimRandom::stream(run_seed, "frame", next_frame).next();
		// What the sensors see besides the world: the cars parked and the
		// traffic and pedestrians passing at this instant, as far as each
		// sensor sees them (a car 300 m off is a few pixels).
		const double time_of_day = hour * 3600.0 + tf;
		if (lidar)
		{
			const Primitives near = changes.at(time_of_day, pose.x, pose.y, o.lidar.max_range_m + 5);
			writer.write(*lidarObservation(*lidar, route, tf, frame_seed, near, o, t0 + tf));
		}
		if (camera)
			writer.write(*stereoObservation(*camera, pose, frame_seed, next_frame, images_dir, o, t0 + tf,
											changes.at(time_of_day, pose.x, pose.y, kCameraSightM)));
		next_frame++;
		if (progress)
		{
			char detail[64];
			const int minutes = int(std::lround(hour * 60));	// 11.9833 is 11:59, not 11:58
			std::snprintf(detail, sizeof detail, "%02d:%02d frame %zu/%zu", minutes / 60, minutes % 60, next_frame,
						  frames);
			progress((run_index + double(next_frame) / frames) / runs, detail);
		}
	}
	writer.close();
	writeTumTrajectory(run.ground_truth, truth);
	run.frames = frames;
	return run;
}

/** The street network: junctions, and each street's ends, width, surface
 * and centre line. */
void writeNetworkJson(std::ostream& j, const StreetNetwork& n)
{
	const auto degree = n.degrees();
	j << "    \"network\": {\n      \"junctions\": [";
	for (size_t i = 0; i < n.nodes.size(); i++)
		j << (i ? ", " : "") << "{\"id\": " << i << ", \"at\": [" << num(n.nodes[i][0]) << ", " << num(n.nodes[i][1])
		  << "], \"arms\": " << degree[i] << "}";
	j << "],\n      \"roundabout\": ";
	if (n.roundabout_radius_m > 0)
		j << "{\"centre\": [" << num(n.roundabout_centre[0]) << ", " << num(n.roundabout_centre[1])
		  << "], \"radius_m\": " << num(n.roundabout_radius_m) << "}";
	else
		j << "null";
	j << ",\n      \"streets\": [\n";
	for (size_t i = 0; i < n.streets.size(); i++)
	{
		const Street& s = n.streets[i];
		j << "        {\"id\": " << i << ", \"from\": " << s.from << ", \"to\": " << s.to << ", \"width_m\": "
		  << num(s.width_m) << ", \"surface\": \"" << (s.gravel ? "gravel" : "asphalt") << "\", \"one_way\": "
		  << (s.one_way ? "true" : "false") << ", \"length_m\": " << num(s.length()) << ", \"points\": [";
		for (size_t k = 0; k < s.points.size(); k++)
			j << (k ? ", " : "") << "[" << num(s.points[k][0]) << ", " << num(s.points[k][1]) << "]";
		j << "]}" << (i + 1 < n.streets.size() ? ",\n" : "\n");
	}
	j << "      ]\n    },\n";
}

/** What comes and goes, and how much of it the drives could meet. */
void writeSceneChangesJson(std::ostream& j, const World& w, const SceneChanges& changes)
{
	size_t counts[3] = {0, 0, 0};
	for (const Transient& t : changes.transients()) counts[size_t(t.kind)]++;
	const SceneChangeOptions& s = changes.options();
	j << "    \"scene_changes\": {\"enabled\": " << (s.enabled ? "true" : "false")
	  << ", \"parking_stay_s\": " << num(s.parking_stay_s) << ", \"traffic_headway_s\": " << num(s.traffic_headway_s)
	  << ", \"pedestrian_headway_s\": " << num(s.pedestrian_headway_s) << ", \"parking_spaces\": " << w.parking.size()
	  << ", \"parked_cars\": " << counts[size_t(TransientKind::ParkedCar)]
	  << ", \"vehicles\": " << counts[size_t(TransientKind::Vehicle)]
	  << ", \"pedestrians\": " << counts[size_t(TransientKind::Pedestrian)]
	  << ", \"withdrawn\": " << changes.withdrawn() << "},\n";
}

void writeWorldJson(const std::string& path, const World& w, const Route& route, const SceneChanges& changes,
					const DriveOptions& o, const LidarSimulator* lidar, const SimulationResult& result)
{
	writeTextFileAtomically(path, [&](std::ostream& j)
	{
		j << "{\n  \"generator\": \"placerec-rawlog simulate\",\n  \"format_version\": 2,\n";
		j << "  \"profile\": \"" << profileName(o.profile) << "\",\n  \"sensor_rig\": \"" << sensorRigName(o.rig)
		  << "\",\n  \"seed\": " << o.seed << ",\n";
		j << "  \"options\": {\"route_length_m\": " << num(o.route_length_m) << ", \"rate_hz\": " << num(o.rate_hz)
		  << ", \"cruise_speed_mps\": " << num(cruiseSpeed(o)) << ", \"max_frames\": " << o.max_frames
		  << ", \"lidar\": " << (o.with_lidar ? "\"" + o.lidar.model + "\"" : "null")
		  << ", \"lidar_format\": \"" << o.lidar_format << "\", \"azimuth_resolution_deg\": "
		  << num(o.lidar.azimuth_resolution_deg) << ", \"max_range_m\": " << num(o.lidar.max_range_m)
		  << ", \"sweep_duration_s\": " << num(o.lidar.sweep_duration_s) << ", \"camera\": " << (o.with_camera ? "true" : "false") << ", \"image_size\": [" << o.camera.width
		  << ", " << o.camera.height << "], \"image_format\": \"" << o.image_format << "\"},\n";
		j << "  \"frame\": \"x east, y north, z up, metres; vehicle x forward, y left, z up\",\n";
		j << "  \"geodetic_origin\": [" << num(o.origin_latitude_deg) << ", " << num(o.origin_longitude_deg) << ", "
		  << num(o.origin_height_m) << "],\n";
		j << "  \"world\": {\n    \"road_width_m\": " << num(w.road_width_m) << ",\n    \"bounds\": [" << num(w.min_x)
		  << ", " << num(w.min_y) << ", " << num(w.max_x) << ", " << num(w.max_y) << "],\n";
		writeNetworkJson(j, w.network);
		j << "    \"terrain_waves\": [";
		for (size_t i = 0; i < w.terrain.waves.size(); i++)
		{
			const auto& v = w.terrain.waves[i];
			j << (i ? ", " : "") << "{\"amplitude_m\": " << num(v.amplitude_m) << ", \"k\": [" << num(v.kx) << ", "
			  << num(v.ky) << "], \"phase\": " << num(v.phase) << "}";
		}
		j << "],\n";
		writeSceneChangesJson(j, w, changes);
		j << "    \"counts\": {\"boxes\": " << w.boxes.size() << ", \"cylinders\": " << w.cylinders.size()
		  << ", \"spheres\": " << w.spheres.size() << ", \"buildings\": " << w.buildings.size() << "},\n";
		// Fields in the order of the network's blocks (StreetNetwork::blocks).
		j << "    \"fields\": [";
		for (size_t i = 0; i < w.fields.size(); i++)
			j << (i ? ", " : "") << "{\"cover\": \"" << groundCoverName(w.fields[i].cover)
			  << "\", \"row_direction_deg\": " << num(w.fields[i].row_direction * 180 / M_PI) << "}";
		j << "],\n";
		j << "    \"buildings\": [\n";
		for (size_t i = 0; i < w.buildings.size(); i++)
		{
			const Building& b = w.buildings[i];
			const Box& x = w.boxes[b.box];
			j << "      {\"id\": " << i << ", \"centre\": [" << num(x.cx) << ", " << num(x.cy) << ", " << num(x.z0)
			  << "], \"size\": [" << num(2 * x.half_x) << ", " << num(2 * x.half_y) << ", " << num(x.height)
			  << "], \"yaw\": " << num(x.yaw) << ", \"style_seed\": " << b.style.seed
			  << ", \"brick\": " << (b.style.brick ? "true" : "false") << ", \"twin_of\": " << b.twin_of << "}"
			  << (i + 1 < w.buildings.size() ? ",\n" : "\n");
		}
		j << "    ]\n  },\n";
		j << "  \"route\": {\"length_m\": " << num(route.length()) << ", \"duration_s\": " << num(route.duration())
		  << ",\n    \"waypoints\": [";
		for (size_t i = 0; i < route.waypoints().size(); i++)
			j << (i ? ", " : "") << "[" << num(route.waypoints()[i][0]) << ", " << num(route.waypoints()[i][1]) << "]";
		j << "],\n    \"streets\": [";
		for (size_t i = 0; i < route.plan().steps.size(); i++)
		{
			const DirectedStreet d = route.plan().steps[i];
			j << (i ? ", " : "") << "[" << streetOf(d) << ", " << (isReversed(d) ? "true" : "false") << "]";
		}
		j << "],\n    \"legs\": [\n";
		for (size_t i = 0; i < route.legs().size(); i++)
		{
			const RouteLeg& l = route.legs()[i];
			j << "      {\"name\": \"" << jsonEscape(l.name) << "\", \"note\": \"" << jsonEscape(l.note)
			  << "\", \"start_m\": " << num(l.start_m) << ", \"end_m\": " << num(l.end_m) << "}"
			  << (i + 1 < route.legs().size() ? ",\n" : "\n");
		}
		j << "    ],\n    \"revisits\": [\n";
		const auto revisits = route.revisits();
		for (size_t i = 0; i < revisits.size(); i++)
		{
			const RouteRevisit& r = revisits[i];
			j << "      {\"kind\": \"" << revisitKindName(r.kind) << "\", \""
			  << (r.kind == RevisitKind::Crossing ? "junction" : "street") << "\": " << r.where
			  << ", \"start_m\": " << num(r.start_m) << ", \"end_m\": " << num(r.end_m)
			  << ", \"earlier_start_m\": " << num(r.earlier_start_m) << ", \"earlier_end_m\": "
			  << num(r.earlier_end_m) << ", \"gap_s\": " << num(r.gap_s) << "}"
			  << (i + 1 < revisits.size() ? ",\n" : "\n");
		}
		j << "    ]\n  },\n  \"sensors\": {\n";
		if (lidar)
		{
			j << "    \"lidar\": {\"label\": \"VELODYNE\", \"model\": \"" << lidar->beams().model << "\", \"beams\": "
			  << lidar->beams().beams() << ", \"columns\": " << lidar->columns() << ", \"elevation_deg\": [";
			for (size_t i = 0; i < lidar->beams().beams(); i++)
				j << (i ? ", " : "") << num(lidar->beams().elevation_rad[i] * 180 / M_PI);
			j << "], \"mount\": [" << num(o.lidar.mount_x_m) << ", 0, " << num(o.lidar.mount_z_m)
			  << "], \"range_noise_m\": " << num(o.lidar.range_noise_m) << "},\n";
		}
		if (o.with_camera)
		{
			const mrpt::img::TCamera K = stereoIntrinsics(o.camera);
			j << "    \"stereo\": {\"label\": \"STEREO\", \"size\": [" << o.camera.width << ", " << o.camera.height
			  << "], \"fx\": " << num(K.fx()) << ", \"fy\": " << num(K.fy()) << ", \"cx\": " << num(K.cx())
			  << ", \"cy\": " << num(K.cy()) << ", \"baseline_m\": " << num(o.camera.baseline_m)
			  << ", \"horizontal_fov_deg\": " << num(o.camera.horizontal_fov_deg) << ", \"mount\": ["
			  << num(o.camera.mount_x_m) << ", " << num(o.camera.mount_y_m) << ", " << num(o.camera.mount_z_m) << "]},\n";
		}
		j << "    \"odometry\": {\"label\": \"ODOMETRY\", \"rate_hz\": " << num(o.odometry_rate_hz) << "},\n";
		j << "    \"gps\": {\"label\": \"GPS\", \"rate_hz\": " << num(o.gps_rate_hz) << ", \"noise_m\": "
		  << num(o.gps_noise_m) << ", \"bias_m\": " << num(o.gps_bias_m) << "}\n  },\n";
		j << "  \"runs\": [\n";
		for (size_t i = 0; i < result.runs.size(); i++)
		{
			const DriveRun& r = result.runs[i];
			j << "    {\"hour\": " << num(r.hour) << ", \"rawlog\": \""
			  << jsonEscape(fs::relative(r.rawlog, o.out_dir).string()) << "\", \"ground_truth\": \""
			  << jsonEscape(fs::relative(r.ground_truth, o.out_dir).string()) << "\", \"frames\": " << r.frames << "}"
			  << (i + 1 < result.runs.size() ? ",\n" : "\n");
		}
		j << "  ]\n}\n";
	});
}
}  // namespace

void validateDriveOptions(const DriveOptions& o)
{
	auto fail = [](const std::string& what) { throw DriveOptionsError(what); };
	if (o.out_dir.empty()) fail("no output folder given");
	if (!(o.rate_hz > 0)) fail("frame rate must be positive (got " + num(o.rate_hz) + ")");
	if (!(o.route_length_m > 0)) fail("route length must be positive");
	if (o.speed_mps < 0 || o.speed_mps > 40) fail("speed must be within 0..40 m/s (0: the profile's)");
	if (!(o.odometry_rate_hz > 0) || !(o.gps_rate_hz > 0)) fail("odometry and GPS rates must be positive");
	if (!o.with_lidar && !o.with_camera) fail("nothing to simulate: both lidar and camera are off");
	if (o.with_lidar)
	{
		try
		{
			simulatedLidarModelName(o.lidar.model);
		}
		catch (const std::invalid_argument& e)
		{
			fail(e.what());
		}
		if (!(o.lidar.azimuth_resolution_deg > 0.01 && o.lidar.azimuth_resolution_deg <= 10))
			fail("lidar azimuth resolution must be within (0.01, 10] degrees");
		if (!(o.lidar.max_range_m > o.lidar.min_range_m && o.lidar.min_range_m >= 0))
			fail("lidar range limits must satisfy 0 <= min < max");
		if (!(o.lidar.sweep_duration_s >= 0 && o.lidar.sweep_duration_s <= 1))
			fail("lidar sweep duration must be within [0, 1] seconds");
		if (o.lidar_format != "rotating" && o.lidar_format != "pointcloud")
			fail("unknown lidar format '" + o.lidar_format + "' (valid: rotating, pointcloud)");
	}
	if (o.with_camera)
	{
		if (o.camera.width < 16 || o.camera.height < 16 || o.camera.width > 4096 || o.camera.height > 4096)
			fail("image size must be within 16..4096 pixels");
		if (o.image_format != "png" && o.image_format != "jpg")
			fail("unknown image format '" + o.image_format + "' (valid: png, jpg)");
	}
	if (!(o.scene.parking_stay_s > 0)) fail("parking stay must be positive (got " + num(o.scene.parking_stay_s) + " s)");
	if (o.scene.traffic_headway_s < 0 || o.scene.pedestrian_headway_s < 0)
		fail("traffic and pedestrian headways must be positive (0: the profile's)");
	for (double h : runHours(o))
		if (!(h >= 0 && h < 24)) fail("time of day must be within [0, 24) hours (got " + num(h) + ")");

	// The output folder must be writable before hours of work start.
	std::error_code ec;
	fs::create_directories(o.out_dir, ec);
	if (ec) fail("cannot create output folder '" + o.out_dir + "': " + ec.message());
	if (!folderWriteFailure(o.out_dir).empty()) fail("output folder '" + o.out_dir + "' is not writable");
}

SimulationResult simulateDrives(const DriveOptions& o, const std::function<void(double, const std::string&)>& progress)
{
	validateDriveOptions(o);
	const World world = generateWorld({o.profile, o.seed, o.route_length_m});
	const Route route(world, cruiseSpeed(o));
	std::unique_ptr<LidarSimulator> lidar;
	if (o.with_lidar) lidar = std::make_unique<LidarSimulator>(world, o.lidar);

	SimulationResult result;
	result.route_length_m = route.length();
	result.route_duration_s = route.duration();
	const auto hours = runHours(o);
	std::vector<OwnDrive> own;
	for (double h : hours) own.push_back({&route, h * 3600.0});
	const SceneChanges changes(world, o.scene, own);
	for (size_t i = 0; i < hours.size(); i++)
		result.runs.push_back(driveOnce(world, route, changes, lidar.get(), o, hours[i], i, hours.size(), progress));
	result.world_json = (fs::path(o.out_dir) / "world.json").string();
	writeWorldJson(result.world_json, world, route, changes, o, lidar.get(), result);
	result.world_map = (fs::path(o.out_dir) / "world.png").string();
	writeWorldMap(result.world_map, world, route);
	return result;
}

}  // namespace placerec::sim
