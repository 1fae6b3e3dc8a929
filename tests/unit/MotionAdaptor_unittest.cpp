/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose2D.h>
#include <placerec/io/MotionAdaptor.h>

using namespace placerec;

namespace
{
mrpt::obs::CObservationGPS gpsFix(double lat, double lon, double h, int quality, double t)
{
	mrpt::obs::CObservationGPS obs;
	obs.timestamp = mrpt::Clock::fromDouble(t);
	mrpt::obs::gnss::Message_NMEA_GGA gga;
	gga.fields.latitude_degrees = lat;
	gga.fields.longitude_degrees = lon;
	gga.fields.altitude_meters = h;
	gga.fields.fix_quality = quality;
	obs.setMsg(gga);
	return obs;
}
}  // namespace

TEST(OdometryBuilder, ChainsActionIncrementsLikePoseComposition)
{
	OdometryBuilder b;
	mrpt::poses::CPose3D expected;
	for (int i = 0; i < 10; i++)
	{
		mrpt::obs::CActionRobotMovement2D a;
		a.timestamp = mrpt::Clock::fromDouble(i);
		const mrpt::poses::CPose2D inc(1.0, 0.1, 0.2);
		a.computeFromOdometry(inc, mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
		ASSERT_TRUE(b.add(a));
		expected = expected + mrpt::poses::CPose3D(inc);
	}
	mrpt::obs::CActionRobotMovement3D a3;
	a3.timestamp = mrpt::Clock::fromDouble(10);
	a3.poseChange.mean = mrpt::poses::CPose3D(0, 0, 1, 0, 0, 0);
	ASSERT_TRUE(b.add(a3));
	expected = expected + a3.poseChange.mean;

	const auto& last = b.trajectory().poses().back();
	EXPECT_NEAR(last.timestamp_s, 10.0, 1e-6);
	EXPECT_NEAR(last.pose.x, expected.x(), 1e-9);
	EXPECT_NEAR(last.pose.y, expected.y(), 1e-9);
	EXPECT_NEAR(last.pose.z, 1.0, 1e-9);
	EXPECT_NEAR(last.pose.yaw, expected.yaw(), 1e-9);
	EXPECT_EQ(b.trajectory().size(), 11u);
}

TEST(OdometryBuilder, TakesAbsoluteOdometryObservations)
{
	OdometryBuilder b;
	mrpt::obs::CObservationOdometry o;
	o.timestamp = mrpt::Clock::fromDouble(5);
	o.odometry = mrpt::poses::CPose2D(3, 4, 0.5);
	ASSERT_TRUE(b.add(o));
	EXPECT_NEAR(b.trajectory().poses()[0].pose.y, 4, 1e-12);
	EXPECT_NEAR(b.trajectory().poses()[0].pose.yaw, 0.5, 1e-12);
	EXPECT_FALSE(b.add(gpsFix(0, 0, 0, 1, 0)));
}

TEST(GpsToEnu, ConvertsFixesToMetresFromTheFirstFix)
{
	GpsToEnu enu{GpsOptions{}};
	const auto p0 = enu.enu(gpsFix(50.2, -110.7, 750, 2, 0));
	ASSERT_TRUE(p0);
	EXPECT_NEAR(p0->x, 0, 1e-6);
	// 0.001 degrees of latitude at 50 N is 111.2 m north (WGS84 meridian
	// arc); 0.001 degrees of longitude is 71.4 m east.
	const auto north = enu.enu(gpsFix(50.201, -110.7, 750, 2, 1));
	EXPECT_NEAR(north->y, 111.23, 0.05);
	EXPECT_NEAR(north->x, 0, 0.01);
	const auto east = enu.enu(gpsFix(50.2, -110.699, 752, 2, 2));
	EXPECT_NEAR(east->x, 71.41, 0.05);
	EXPECT_NEAR(east->z, 2.0, 0.01);
	EXPECT_EQ(enu.track().size(), 3u);
}

TEST(GpsToEnu, RejectsPoorFixesAndHonoursAFixedOrigin)
{
	GpsOptions opts;
	opts.origin = "fixed";
	opts.origin_latitude_deg = 50.2;
	opts.origin_longitude_deg = -110.7;
	opts.min_fix_quality = 4;
	GpsToEnu enu(opts);
	EXPECT_FALSE(enu.enu(gpsFix(50.201, -110.7, 0, 1, 0))) << "quality 1 < 4";
	EXPECT_FALSE(enu.enu(gpsFix(50.201, -110.7, 0, 0, 0))) << "no fix";
	const auto p = enu.enu(gpsFix(50.201, -110.7, 0, 4, 1));
	ASSERT_TRUE(p);
	EXPECT_NEAR(p->y, 111.23, 0.05);
}

TEST(GpsToEnu, UsesOneReceiverOnly)
{
	GpsToEnu enu{GpsOptions{}};
	auto a = gpsFix(50.2, -110.7, 750, 2, 0);
	a.sensorLabel = "GPS_FRONT";
	auto b = gpsFix(50.3, -110.7, 750, 2, 1);
	b.sensorLabel = "GPS_REAR";
	EXPECT_TRUE(enu.enu(a));
	EXPECT_FALSE(enu.enu(b)) << "a second receiver's fixes would mix into the track";
	EXPECT_EQ(enu.track().size(), 1u);
}
