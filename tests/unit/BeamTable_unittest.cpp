/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/core/BeamTable.h>

#include <cmath>
#include <random>

using namespace placerec;

TEST(BeamTable, SimulatedModelsHaveTheirStatedBeams)
{
	const auto t32 = simulatedBeamTable("PLACEREC_SIM32");
	ASSERT_TRUE(t32);
	ASSERT_EQ(t32->beams(), 32u);
	EXPECT_NEAR(t32->elevation_rad.front() * 180 / M_PI, -25.0, 1e-9);
	EXPECT_NEAR(t32->elevation_rad.back() * 180 / M_PI, 15.0, 1e-9);
	const auto t64 = simulatedBeamTable("PLACEREC_SIM64");
	ASSERT_TRUE(t64);
	EXPECT_EQ(t64->beams(), 64u);
	EXPECT_FALSE(simulatedBeamTable("VLP16"));
}

// Oracle: points generated from known (beam, azimuth, range) are recovered
// exactly (to the range quantisation) by the reconstruction.
TEST(BeamTable, ReconstructsPointsOfASyntheticRangeImage)
{
	const BeamTable beams = *simulatedBeamTable("PLACEREC_SIM32");
	RangeImage img;
	img.rows = 32;
	img.columns = 360;
	img.range_resolution_m = 0.002;
	img.start_azimuth_rad = 0.3;
	img.azimuth_span_rad = 2 * M_PI;
	img.range.assign(size_t(img.rows) * img.columns, 0);
	std::mt19937 rng(7);
	std::uniform_int_distribution<int> raw(400, 40000);  // 0.8 .. 80 m
	for (auto& r : img.range)
		if (rng() % 4 != 0) r = uint16_t(raw(rng));

	const LidarCloud cloud = cloudFromRangeImage(img, beams, 1.0, 70.0);
	ASSERT_TRUE(cloud.isOrganised());
	size_t expected = 0;
	for (auto r : img.range)
		if (r && r * 0.002 >= 1.0 && r * 0.002 <= 70.0) expected++;
	ASSERT_EQ(cloud.size(), expected);

	for (size_t i = 0; i < cloud.size(); i++)
	{
		const auto& p = cloud.points_sensor[i];
		const double d = img.range[size_t(cloud.ring[i]) * img.columns + cloud.column[i]] * 0.002;
		const double elev = beams.elevation_rad[cloud.ring[i]];
		const double az = 0.3 + cloud.column[i] * 2 * M_PI / 360;
		EXPECT_NEAR(p.norm(), d, 1e-4 * d);
		EXPECT_NEAR(std::asin(p.z() / p.norm()), elev, 1e-5);
		// Clockwise azimuth: y = -xy sin(a).
		EXPECT_NEAR(std::remainder(std::atan2(-p.y(), p.x()) - az, 2 * M_PI), 0.0, 1e-5);
	}
}

TEST(BeamTable, RejectsATableWithTooFewBeams)
{
	RangeImage img;
	img.rows = 64;
	img.columns = 4;
	img.range.assign(256, 1000);
	EXPECT_THROW(cloudFromRangeImage(img, *simulatedBeamTable("PLACEREC_SIM32"), 0, 100), std::invalid_argument);
}
