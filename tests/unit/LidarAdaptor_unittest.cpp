/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CRawlog.h>
#include <placerec/io/LidarAdaptor.h>

#include <algorithm>
#include <limits>

#include "TestData.h"

using namespace placerec;
using placerec::test::mrptDataset;

namespace
{
template <class T>
std::shared_ptr<T> firstObservation(const std::string& rawlog)
{
	mrpt::obs::CRawlog r;
	EXPECT_TRUE(r.loadFromRawLogFile(rawlog));
	for (size_t i = 0; i < r.size(); i++)
		if (auto o = std::dynamic_pointer_cast<T>(r.getAsObservation(i))) return o;
	return nullptr;
}

/** Distance from each point of `a` to its nearest point in `b`, sorted. */
std::vector<double> nearestDistances(const LidarCloud& a, const LidarCloud& b)
{
	mrpt::maps::CSimplePointsMap map;
	for (const auto& p : b.points_sensor) map.insertPoint(p.x(), p.y(), p.z());
	std::vector<double> d;
	for (const auto& p : a.points_sensor)
	{
		float x, y, z, d2;
		map.kdTreeClosestPoint3D(p.x(), p.y(), p.z(), x, y, z, d2);
		d.push_back(std::sqrt(d2));
	}
	std::sort(d.begin(), d.end());
	return d;
}
}  // namespace

TEST(LidarAdaptor, VelodyneVlp16PacketsGiveMrptsPointCountWithDefaultCalibration)
{
	auto obs = firstObservation<mrpt::obs::CObservationVelodyneScan>(mrptDataset("test_velodyne_VLP16.rawlog"));
	ASSERT_TRUE(obs);
	// Without calibration the model comes from the packets' model byte.
	obs->calibration.clear();
	const auto cloud = lidarCloudFromObservation(*obs, LidarReadingOptions{});
	ASSERT_TRUE(cloud);
	EXPECT_EQ(cloud->size(), 11305u);
	EXPECT_EQ(cloud->lidar_model, "VLP16");
	EXPECT_EQ(cloud->rows, 16);
	EXPECT_TRUE(cloud->isOrganised());
	EXPECT_TRUE(cloud->hasIntensity());
	EXPECT_NEAR(cloud->sensor_pose_on_vehicle.z, 0.09, 1e-6);
	EXPECT_EQ(cloud->sensor_label, obs->sensorLabel);
	for (size_t i = 0; i < cloud->size(); i++)
	{
		ASSERT_LT(cloud->ring[i], 16);
		ASSERT_LT(cloud->column[i], cloud->columns);
		ASSERT_GE(cloud->points_sensor[i].norm(), 1.0f);
	}
}

TEST(LidarAdaptor, VelodyneDecodingMatchesMrptsOwnPointCloud)
{
	auto obs = firstObservation<mrpt::obs::CObservationVelodyneScan>(mrptDataset("test_velodyne_VLP16.rawlog"));
	ASSERT_TRUE(obs);
	const auto cloud = lidarCloudFromObservation(*obs, LidarReadingOptions{});
	obs->generatePointCloud();
	ASSERT_EQ(cloud->size(), obs->point_cloud.size());
	for (size_t i = 0; i < cloud->size(); i += 97)
	{
		EXPECT_FLOAT_EQ(cloud->points_sensor[i].x(), obs->point_cloud.x[i]);
		EXPECT_FLOAT_EQ(cloud->points_sensor[i].y(), obs->point_cloud.y[i]);
		EXPECT_FLOAT_EQ(cloud->points_sensor[i].z(), obs->point_cloud.z[i]);
	}
}

TEST(LidarAdaptor, RotatingScanGivesTheSameCountAndGeometryAsTheRawPackets)
{
	auto velo = firstObservation<mrpt::obs::CObservationVelodyneScan>(mrptDataset("test_velodyne_VLP16.rawlog"));
	auto rot = firstObservation<mrpt::obs::CObservationRotatingScan>(mrptDataset("rot_scan_velodyne.rawlog"));
	ASSERT_TRUE(velo);
	ASSERT_TRUE(rot);
	const LidarReadingOptions opts;
	const auto a = *lidarCloudFromObservation(*velo, opts);
	const auto b = *lidarCloudFromObservation(*rot, opts);
	EXPECT_EQ(b.size(), 11305u);
	EXPECT_EQ(b.size(), a.size());
	EXPECT_EQ(b.lidar_model, "VLP16");
	EXPECT_TRUE(b.isOrganised());
	EXPECT_EQ(b.columns, 1800u) << "one column per VLP-16 firing sequence";

	// Same geometry: the rotating scan stores ranges, not beam angles, so its
	// points are rebuilt from the VLP-16 beam table and a uniform firing
	// period. Tolerance: median 3 cm, 95th percentile 10 cm, both ways.
	for (const auto& d : {nearestDistances(a, b), nearestDistances(b, a)})
	{
		EXPECT_LT(d[d.size() / 2], 0.03);
		EXPECT_LT(d[d.size() * 95 / 100], 0.10);
	}
	// Rows are MRPT's laser ids in both sources.
	std::vector<size_t> per_ring_a(16), per_ring_b(16);
	for (auto r : a.ring) per_ring_a[r]++;
	for (auto r : b.ring) per_ring_b[r]++;
	EXPECT_EQ(per_ring_a, per_ring_b);
}

TEST(LidarAdaptor, RotatingScanWithUnknownModelUsesTheConfiguredDefault)
{
	auto rot = firstObservation<mrpt::obs::CObservationRotatingScan>(mrptDataset("rot_scan_velodyne.rawlog"));
	ASSERT_TRUE(rot);
	rot->lidarModel = "UNKNOWN_SCANNER";
	LidarReadingOptions opts;
	opts.default_lidar_model = "HDL32";  // too few beams is fine; 32 >= 16 rows
	EXPECT_EQ(lidarCloudFromObservation(*rot, opts)->lidar_model, "HDL32");
	opts.default_lidar_model = "VLP16";
	EXPECT_EQ(lidarCloudFromObservation(*rot, opts)->size(), 11305u);
}

TEST(LidarAdaptor, BeamTablesOfMrptModels)
{
	for (const auto& [name, beams] : std::vector<std::pair<std::string, size_t>>{
			 {"VLP16", 16}, {"VLP-16", 16}, {"HDL32", 32}, {"HDL-32E", 32}, {"PLACEREC_SIM64", 64}})
	{
		const auto t = lidarBeamTable(name);
		ASSERT_TRUE(t) << name;
		EXPECT_EQ(t->beams(), beams) << name;
	}
	EXPECT_FALSE(lidarBeamTable("OS1-128"));
	// MRPT 2.5.8's embedded HDL-64 calibration does not parse (its YAML text
	// is opened as a file name): no table, rather than a wrong one.
	const auto hdl64 = lidarBeamTable("HDL64");
	if (hdl64) EXPECT_EQ(hdl64->beams(), 64u);
	// VLP-16: beams at -15..15 degrees in 2 degree steps, interleaved.
	const auto vlp = *lidarBeamTable("VLP16");
	EXPECT_NEAR(vlp.elevation_rad[0] * 180 / M_PI, -15.0, 1e-6);
	EXPECT_NEAR(vlp.elevation_rad[1] * 180 / M_PI, 1.0, 1e-6);
}

TEST(LidarAdaptor, PointCloudObservationRoundTrip)
{
	LidarCloud c;
	c.points_sensor = {{1, 2, 3}, {-4, 5.5f, 0.25f}, {30, -1, 2}};
	c.intensity = {0.1f, 0.5f, 1.0f};
	c.timestamp_s = 1234.5;
	c.sensor_label = "LIDAR";
	c.sensor_pose_on_vehicle = mrpt::math::TPose3D(0.5, 0, 1.8, 0.1, 0, 0);
	const auto obs = pointCloudObservation(c);
	LidarReadingOptions all;
	all.min_range_m = 0;
	const auto back = *lidarCloudFromObservation(*obs, all);
	ASSERT_EQ(back.size(), 3u);
	for (size_t i = 0; i < 3; i++)
	{
		EXPECT_EQ(back.points_sensor[i], c.points_sensor[i]);
		EXPECT_FLOAT_EQ(back.intensity[i], c.intensity[i]);
	}
	EXPECT_NEAR(back.timestamp_s, 1234.5, 1e-6);
	EXPECT_EQ(back.sensor_label, "LIDAR");
	EXPECT_NEAR(back.sensor_pose_on_vehicle.yaw, 0.1, 1e-12);
	EXPECT_FALSE(back.isOrganised());
	// The range filter applies to every source.
	LidarReadingOptions near;
	near.max_range_m = 10;
	EXPECT_EQ(lidarCloudFromObservation(*obs, near)->size(), 2u);
}

TEST(LidarAdaptor, NanAndInfinitePointsAreDropped)
{
	// Point-cloud files mark "no return" by NaN (PCD) or write infinities;
	// neither may reach a k-d tree or a grid cell.
	const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
	LidarCloud c;
	c.points_sensor = {{1, 2, 3}, {nan, nan, nan}, {nan, 1, 1}, {inf, 0, 0}, {1, -inf, 0}, {-4, 5.5f, 0.25f}};
	LidarReadingOptions all;
	all.min_range_m = 0;
	const auto back = *lidarCloudFromObservation(*pointCloudObservation(c), all);
	ASSERT_EQ(back.size(), 2u);
	EXPECT_EQ(back.points_sensor[0], c.points_sensor[0]);
	EXPECT_EQ(back.points_sensor[1], c.points_sensor[5]);
}

TEST(LidarAdaptor, NonLidarObservationsGiveNothing)
{
	mrpt::obs::CRawlog r;
	ASSERT_TRUE(r.loadFromRawLogFile(mrptDataset("tests_rgbd.rawlog")));
	size_t seen = 0;
	for (size_t i = 0; i < r.size(); i++)
		if (auto o = r.getAsObservation(i))
		{
			EXPECT_FALSE(isLidarObservation(*o));
			EXPECT_FALSE(lidarCloudFromObservation(*o, LidarReadingOptions{}));
			seen++;
		}
	EXPECT_GT(seen, 0u);
}
