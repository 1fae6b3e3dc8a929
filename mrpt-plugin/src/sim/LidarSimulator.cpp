/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/sim/LidarSimulator.h>
#include <placerec/sim/SimRandom.h>

#include <cmath>
#include <optional>
#include <stdexcept>

namespace placerec::sim
{
std::string simulatedLidarModelName(const std::string& model)
{
	if (model == "hdl64e") return "PLACEREC_SIM_HDL64E";
	if (model == "hdl32e") return "PLACEREC_SIM_HDL32E";
	if (model == "vlp16") return "PLACEREC_SIM_VLP16";
	throw std::invalid_argument("unknown lidar model '" + model + "' (valid: hdl64e, hdl32e, vlp16)");
}

namespace
{
/** Surface reflectivity as the lidar reports it (0-255). */
uint8_t reflectivity(const RayHit& hit)
{
	if (!hit.material) return hit.on_road ? 55 : 30;
	switch (*hit.material)
	{
		case Material::Pavement: return 45;
		case Material::Kerb: return 60;
		case Material::Facade: return 90;
		case Material::Roof: return 80;
		case Material::CarBody: return 120;
		case Material::CarGlass: return 20;
		case Material::Pole: return 100;
		case Material::Trunk: return 50;
		case Material::Foliage: return 35;
		case Material::Fence: return 70;
		case Material::Sign: return 250;  // retro-reflective
		case Material::Hay: return 75;
		case Material::Clothing: return 40;
	}
	return 50;
}

/** Whether a ray from the sensor (in the vehicle frame at `mount`) meets
 * the vehicle body (LidarSimOptions::body_*). */
bool hitsVehicle(const LidarSimOptions& o, const double mount[3], const double d[3])
{
	const double lo[3] = {o.body_rear_m, -o.body_half_width_m, 0.0},
				 hi[3] = {o.body_front_m, o.body_half_width_m, o.body_height_m};
	double t0 = 0, t1 = 1e9;
	for (int a = 0; a < 3; a++)
	{
		if (std::abs(d[a]) < 1e-12)
		{
			if (mount[a] < lo[a] || mount[a] > hi[a]) return false;
			continue;
		}
		double ta = (lo[a] - mount[a]) / d[a], tb = (hi[a] - mount[a]) / d[a];
		if (ta > tb) std::swap(ta, tb);
		t0 = std::max(t0, ta);
		t1 = std::min(t1, tb);
		if (t0 > t1) return false;
	}
	return true;
}
}  // namespace

mrpt::obs::CObservationRotatingScan::Ptr rotatingScanObservation(
	const SimulatedSweep& sweep, double min_range_m, double max_range_m)
{
	const RangeImage& img = sweep.image;
	auto obs = mrpt::obs::CObservationRotatingScan::Create();
	obs->rowCount = img.rows;
	obs->columnCount = uint16_t(img.columns);
	obs->rangeImage.resize(img.rows, img.columns);
	obs->intensityImage.resize(img.rows, img.columns);
	for (int r = 0; r < int(img.rows); r++)
		for (int c = 0; c < int(img.columns); c++)
		{
			const size_t i = size_t(r) * img.columns + size_t(c);
			obs->rangeImage(r, c) = img.range[i];
			obs->intensityImage(r, c) = img.intensity[i];
		}
	obs->rangeResolution = img.range_resolution_m;
	obs->startAzimuth = img.start_azimuth_rad;
	obs->azimuthSpan = img.azimuth_span_rad;
	obs->sweepDuration = sweep.duration_s;
	obs->lidarModel = sweep.lidar_model;
	obs->minRange = min_range_m;
	obs->maxRange = max_range_m;
	obs->sensorPose = mrpt::poses::CPose3D(sweep.sensor_on_vehicle);
	return obs;
}

LidarSimulator::LidarSimulator(const World& world, const LidarSimOptions& options)
	: m_opts(options), m_caster(world)
{
	const auto table = simulatedBeamTable(simulatedLidarModelName(options.model));
	m_beams = *table;
	if (!(options.azimuth_resolution_deg > 0))
		throw std::invalid_argument("lidar azimuth resolution must be positive");
	m_columns = uint32_t(std::lround(360.0 / options.azimuth_resolution_deg));
	if (m_columns < 1 || m_columns > 65535)
		throw std::invalid_argument("lidar azimuth resolution gives an unusable column count");
	const double mount[3] = {options.mount_x_m, 0, options.mount_z_m};
	const double step = 2 * M_PI / m_columns;
	for (size_t r = 0; r < m_beams.beams(); r++)
	{
		const double e = m_beams.elevation_rad[r];
		for (uint32_t c = 0; c < m_columns; c++)
		{
			// The reader's convention (BeamTable.h): azimuth clockwise.
			const double a = c * step;
			const std::array<double, 3> dir{std::cos(e) * std::cos(a), -std::cos(e) * std::sin(a), std::sin(e)};
			m_directions.push_back(dir);
			m_ego_blocked.push_back(hitsVehicle(options, mount, dir.data()));
		}
	}
}

SimulatedSweep LidarSimulator::sweep(
	const mrpt::math::TPose3D& vehicle_pose, uint64_t noise_seed, const Primitives* transients) const
{
	return sweep([&](double) { return vehicle_pose; }, 0.0, noise_seed, transients);
}

SimulatedSweep LidarSimulator::sweep(
	const VehiclePoseAt& vehicle_pose_at, double duration_s, uint64_t noise_seed, const Primitives* transients) const
{
	SimulatedSweep out;
	out.lidar_model = m_beams.model;
	out.sensor_on_vehicle = {m_opts.mount_x_m, 0, m_opts.mount_z_m, 0, 0, 0};
	out.duration_s = duration_s;

	// Where the sensor is when each column fires (one pose for an instant
	// sweep), found before the columns are spread over threads.
	struct SensorAt
	{
		mrpt::math::CMatrixDouble33 R;
		double o[3];
	};
	const auto sensorAt = [&](double dt) {
		const mrpt::poses::CPose3D sensor =
			mrpt::poses::CPose3D(vehicle_pose_at(dt)) + mrpt::poses::CPose3D(out.sensor_on_vehicle);
		return SensorAt{sensor.getRotationMatrix(), {sensor.x(), sensor.y(), sensor.z()}};
	};
	std::vector<SensorAt> sensor_at;
	if (duration_s > 0)
	{
		sensor_at.reserve(m_columns);
		for (uint32_t c = 0; c < m_columns; c++) sensor_at.push_back(sensorAt(columnFiringOffsetS(c, m_columns, duration_s)));
	}
	else
		sensor_at.push_back(sensorAt(0));

	RangeImage& img = out.image;
	img.rows = uint16_t(m_beams.beams());
	img.columns = m_columns;
	img.range_resolution_m = std::max(0.002, m_opts.max_range_m / 65000.0);
	img.start_azimuth_rad = 0;
	img.azimuth_span_rad = 2 * M_PI;
	img.range.assign(size_t(img.rows) * img.columns, 0);
	img.intensity.assign(img.range.size(), 0);

	// The things there now, with their bounds found once for every ray.
	const std::optional<TransientScene> now =
		transients ? std::optional<TransientScene>(std::in_place, *transients) : std::nullopt;
	const int columns = int(m_columns);
#pragma omp parallel for schedule(dynamic, 16)
	for (int c = 0; c < columns; c++)
	{
		const SensorAt& sensor = sensor_at[sensor_at.size() == 1 ? 0 : size_t(c)];
		const auto& R = sensor.R;
		const double* o = sensor.o;
		// One noise stream per column: the result does not depend on how
		// columns are spread over threads.
		SimRandom rng = SimRandom::stream(noise_seed, "lidar-column", uint64_t(c));
		for (size_t r = 0; r < img.rows; r++)
		{
			const size_t idx = r * img.columns + size_t(c);
			const bool passes_canopy = rng.chance(m_opts.foliage_gap);
			const bool dropped = rng.chance(m_opts.dropout);
			const double noise = rng.normal(0, m_opts.range_noise_m);
			// A crown or a hedge is leaves and air: a beam that does not pass
			// through returns from a leaf somewhere inside, not from the
			// clump's outline (exponential depth, capped).
			const double into_leaves = std::min(1.5, -m_opts.foliage_depth_m * std::log(1.0 - rng.uniform()));
			if (m_ego_blocked[idx] || dropped) continue;
			const auto& ds = m_directions[idx];
			double d[3];
			for (int k = 0; k < 3; k++) d[k] = R(k, 0) * ds[0] + R(k, 1) * ds[1] + R(k, 2) * ds[2];
			const auto hit = m_caster.cast(o, d, m_opts.max_range_m, passes_canopy, now ? &*now : nullptr);
			if (!hit) continue;
			const double range = hit->range_m + noise +
								 (hit->material && *hit->material == Material::Foliage ? into_leaves : 0.0);
			if (range < m_opts.min_range_m || range > m_opts.max_range_m) continue;
			img.range[idx] = uint16_t(std::lround(range / img.range_resolution_m));
			img.intensity[idx] = reflectivity(*hit);
		}
	}
	return out;
}

}  // namespace placerec::sim
