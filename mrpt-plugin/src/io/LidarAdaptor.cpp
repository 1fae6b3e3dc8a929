/* Multi-sensor place recognition (placerec). */
#include <mrpt/maps/CPointsMap.h>
#include <mrpt/maps/CPointsMapXYZI.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/VelodyneCalibration.h>
#include <placerec/io/LidarAdaptor.h>

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace placerec
{
using mrpt::obs::CObservationPointCloud;
using mrpt::obs::CObservationRotatingScan;
using mrpt::obs::CObservationVelodyneScan;

std::string canonicalLidarModel(const std::string& name)
{
	if (name == "VLP-16" || name == "VLP16" || name == "Puck") return "VLP16";
	if (name == "HDL-32E" || name == "HDL-32" || name == "HDL32") return "HDL32";
	if (name == "HDL-64E" || name == "HDL-64" || name == "HDL64") return "HDL64";
	return name;
}

BeamTable beamTableFromCalibration(
	const mrpt::obs::VelodyneCalibration& calibration, const std::string& model)
{
	BeamTable t;
	t.model = model;
	const size_t n = calibration.laser_corrections.size();
	for (size_t i = 0; i < n; i++)
	{
		const auto& c = calibration.laser_corrections[i];
		t.elevation_rad.push_back(c.verticalCorrection * M_PI / 180.0);
		t.azimuth_correction_rad.push_back(c.azimuthCorrection * M_PI / 180.0);
		// Firing time within a column: VLP-16 lasers fire 2.304 us apart in
		// a 55.296 us sequence; HDL-32E 1.152 us apart in 46.08 us; the
		// HDL-64E's banks fire together (Velodyne user manuals).
		double fraction = 0;
		if (n == 16) fraction = i * 2.304 / 55.296;
		if (n == 32) fraction = i * 1.152 / 46.08;
		t.firing_fraction.push_back(fraction);
	}
	return t;
}

std::optional<BeamTable> lidarBeamTable(const std::string& model)
{
	const std::string m = canonicalLidarModel(model);
	if (auto sim = simulatedBeamTable(m); sim) return sim;
	if (m != "VLP16" && m != "HDL32" && m != "HDL64") return std::nullopt;
	// MRPT caches the parsed calibration, but prints a long error each time
	// one fails to parse (HDL64 in MRPT 2.5.8): remember failures too.
	static std::mutex mutex;
	static std::map<std::string, std::optional<BeamTable>> tables;
	std::lock_guard<std::mutex> lock(mutex);
	if (auto it = tables.find(m); it != tables.end()) return it->second;
	const auto& calib = mrpt::obs::VelodyneCalibration::LoadDefaultCalibration(m);
	auto& t = tables[m];
	if (!calib.empty()) t = beamTableFromCalibration(calib, m);
	return t;
}

double lidarObservationTime(const mrpt::obs::CObservation& obs)
{
	const double t = mrpt::Clock::toDouble(obs.timestamp);
	const auto* r = dynamic_cast<const CObservationRotatingScan*>(&obs);
	if (!r || r->sweepDuration == 0) return t;
	if (!(r->sweepDuration > 0 && r->sweepDuration <= kMaxSweepDurationS))
		throw std::runtime_error(
			"rotating scan's sweepDuration " + std::to_string(r->sweepDuration) +
			" s is not within [0, " + std::to_string(int(kMaxSweepDurationS)) +
			"] seconds");
	return t + r->sweepDuration / 2;
}

bool isLidarObservation(const mrpt::obs::CObservation& obs)
{
	return dynamic_cast<const CObservationVelodyneScan*>(&obs) ||
		dynamic_cast<const CObservationRotatingScan*>(&obs) ||
		dynamic_cast<const CObservationPointCloud*>(&obs);
}

namespace
{
/** Receives MRPT's decoded Velodyne points straight into a LidarCloud. */
class CloudSink : public CObservationVelodyneScan::PointCloudStorageWrapper
{
   public:
	CloudSink(LidarCloud& out, uint32_t columns, double first_azimuth_deg)
		: m_out(out), m_columns(columns), m_first_az_deg(first_azimuth_deg)
	{
	}
	void reserve(std::size_t n) override { m_out.reserve(n, true, true); }
	void add_point(
		float x, float y, float z, uint8_t intensity,
		const mrpt::system::TTimeStamp&, const float azimuth_deg,
		uint16_t laser_id) override
	{
		m_out.points_sensor.emplace_back(x, y, z);
		m_out.intensity.push_back(intensity / 255.0f);
		m_out.ring.push_back(laser_id);
		// Column = azimuth bin of one firing period, counted from the
		// sweep's first azimuth.
		double rel = std::fmod(azimuth_deg - m_first_az_deg, 360.0);
		if (rel < 0) rel += 360.0;
		auto col = static_cast<uint32_t>(rel / 360.0 * m_columns);
		m_out.column.push_back(std::min(col, m_columns - 1));
	}

   private:
	LidarCloud& m_out;
	uint32_t m_columns;
	double m_first_az_deg;
};

std::string velodyneModelFromPackets(const CObservationVelodyneScan& o)
{
	if (o.scan_packets.empty()) return {};
	switch (o.scan_packets.front().velodyne_model_ID)
	{
		case 0x21: return "HDL32";
		case 0x22: return "VLP16";
		default: return {};
	}
}

void copyCommon(const mrpt::obs::CObservation& obs, LidarCloud& c)
{
	mrpt::poses::CPose3D pose;
	obs.getSensorPose(pose);
	c.sensor_pose_on_vehicle = pose.asTPose();
	c.timestamp_s = mrpt::Clock::toDouble(obs.timestamp);
	c.sensor_label = obs.sensorLabel;
}

LidarCloud fromVelodyne(
	const CObservationVelodyneScan& o, const LidarReadingOptions& opts)
{
	if (o.scan_packets.empty())
		throw std::runtime_error("Velodyne observation has no data packets");
	CObservationVelodyneScan copy = o;
	std::string model = velodyneModelFromPackets(o);
	if (copy.calibration.empty())
	{
		if (model.empty()) model = opts.default_lidar_model;
		copy.calibration =
			mrpt::obs::VelodyneCalibration::LoadDefaultCalibration(model);
		if (copy.calibration.empty())
			throw std::runtime_error(
				"Velodyne observation has no calibration and MRPT has no "
				"default calibration for model '" + model + "'");
	}
	const size_t lasers = copy.calibration.laser_corrections.size();
	if (model.empty()) model = lasers == 64 ? "HDL64" : opts.default_lidar_model;

	LidarCloud cloud;
	copyCommon(o, cloud);
	cloud.lidar_model = model;
	cloud.rows = static_cast<uint16_t>(lasers);
	// One column per firing sequence of `lasers` returns (single return).
	cloud.columns = static_cast<uint32_t>(std::max<size_t>(
		1, o.scan_packets.size() * CObservationVelodyneScan::SCANS_PER_PACKET /
			   std::max<size_t>(lasers, 1)));

	CObservationVelodyneScan::TGeneratePointCloudParameters p;
	p.minDistance = float(opts.min_range_m);
	p.maxDistance = float(opts.max_range_m);
	const double first_az_deg =
		0.01 * o.scan_packets.front().blocks[0].rotation();
	CloudSink sink(cloud, cloud.columns, first_az_deg);
	copy.generatePointCloud(sink, p);
	return cloud;
}

LidarCloud fromRotatingScan(
	const CObservationRotatingScan& o, const LidarReadingOptions& opts)
{
	std::string model = canonicalLidarModel(o.lidarModel);
	auto beams = lidarBeamTable(model);
	if (!beams)
	{
		model = opts.default_lidar_model;
		beams = lidarBeamTable(model);
	}
	if (!beams)
		throw std::runtime_error(
			"no beam table for rotating-scan lidar model '" + o.lidarModel + "'");
	if (o.rangeImage.rows() != o.rowCount || o.rangeImage.cols() != o.columnCount)
		throw std::runtime_error(
			"rotating scan's range image size does not match rowCount x "
			"columnCount");

	RangeImage img;
	img.rows = o.rowCount;
	img.columns = o.columnCount;
	img.range_resolution_m = o.rangeResolution;
	img.start_azimuth_rad = o.startAzimuth;
	img.azimuth_span_rad = o.azimuthSpan;

	// MRPT 2.5's fromVelodyne() sizes the image with one column per return
	// (packets x 384) but fills one column per firing sequence, i.e. only
	// the first columnCount / rowCount columns. Detect that layout, so the
	// azimuth step is the firing period and not 1/rowCount of it.
	uint32_t used = 0;
	for (int r = 0; r < o.rangeImage.rows(); r++)
		for (int c = o.rangeImage.cols() - 1; c >= int(used); c--)
			if (o.rangeImage(r, c) != 0)
			{
				used = c + 1;
				break;
			}
	if (o.rowCount > 1 && o.columnCount % o.rowCount == 0 &&
		used <= o.columnCount / o.rowCount)
		img.columns = o.columnCount / o.rowCount;

	img.range.resize(size_t(img.rows) * img.columns);
	const bool with_intensity = o.intensityImage.rows() == o.rowCount &&
		o.intensityImage.cols() == o.columnCount;
	if (with_intensity) img.intensity.resize(img.range.size());
	for (uint16_t r = 0; r < img.rows; r++)
		for (uint32_t c = 0; c < img.columns; c++)
		{
			img.range[size_t(r) * img.columns + c] = o.rangeImage(r, c);
			if (with_intensity)
				img.intensity[size_t(r) * img.columns + c] =
					o.intensityImage(r, c);
		}

	const double min_range = std::max(opts.min_range_m, o.minRange);
	LidarCloud cloud =
		cloudFromRangeImage(img, *beams, min_range, opts.max_range_m);
	copyCommon(o, cloud);
	cloud.lidar_model = beams->model;
	cloud.timestamp_s = lidarObservationTime(o);
	cloud.sweep_duration_s = o.sweepDuration;
	return cloud;
}

LidarCloud fromPointCloud(
	const CObservationPointCloud& o, const LidarReadingOptions& opts)
{
	o.load();
	if (!o.pointcloud)
		throw std::runtime_error("point-cloud observation holds no cloud");
	const auto& map = *o.pointcloud;
	const auto& xs = map.getPointsBufferRef_x();
	const auto& ys = map.getPointsBufferRef_y();
	const auto& zs = map.getPointsBufferRef_z();
	const auto* xyzi = dynamic_cast<const mrpt::maps::CPointsMapXYZI*>(&map);

	LidarCloud cloud;
	copyCommon(o, cloud);
	cloud.reserve(xs.size(), xyzi != nullptr, false);
	const double min2 = opts.min_range_m * opts.min_range_m;
	const double max2 = opts.max_range_m * opts.max_range_m;
	for (size_t i = 0; i < xs.size(); i++)
	{
		const Eigen::Vector3f p(xs[i], ys[i], zs[i]);
		const double r2 = p.squaredNorm();
		// Written so that NaN (a point-cloud file's "no return") is dropped
		// with the out-of-range points.
		if (!(r2 >= min2 && r2 <= max2)) continue;
		cloud.points_sensor.push_back(p);
		if (xyzi) cloud.intensity.push_back(xyzi->getPointIntensity_fast(i));
	}
	return cloud;
}

}  // namespace

std::optional<LidarCloud> lidarCloudFromObservation(
	const mrpt::obs::CObservation& obs, const LidarReadingOptions& options)
{
	if (const auto* v = dynamic_cast<const CObservationVelodyneScan*>(&obs); v)
		return fromVelodyne(*v, options);
	if (const auto* r = dynamic_cast<const CObservationRotatingScan*>(&obs); r)
		return fromRotatingScan(*r, options);
	if (const auto* p = dynamic_cast<const CObservationPointCloud*>(&obs); p)
		return fromPointCloud(*p, options);
	return std::nullopt;
}

mrpt::obs::CObservation::Ptr pointCloudObservation(const LidarCloud& cloud)
{
	auto obs = CObservationPointCloud::Create();
	obs->timestamp = mrpt::Clock::fromDouble(cloud.timestamp_s);
	obs->sensorLabel = cloud.sensor_label;
	obs->sensorPose = mrpt::poses::CPose3D(cloud.sensor_pose_on_vehicle);
	if (cloud.hasIntensity())
	{
		auto map = mrpt::maps::CPointsMapXYZI::Create();
		map->reserve(cloud.size());
		for (size_t i = 0; i < cloud.size(); i++)
		{
			const auto& p = cloud.points_sensor[i];
			map->insertPointFast(p.x(), p.y(), p.z());
			map->setPointIntensity(i, cloud.intensity[i]);
		}
		obs->pointcloud = map;
	}
	else
	{
		auto map = mrpt::maps::CSimplePointsMap::Create();
		map->reserve(cloud.size());
		for (const auto& p : cloud.points_sensor) map->insertPointFast(p.x(), p.y(), p.z());
		obs->pointcloud = map;
	}
	return obs;
}

}  // namespace placerec
