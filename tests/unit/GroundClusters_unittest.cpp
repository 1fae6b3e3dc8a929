/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/core/GroundClusters.h>

#include <cmath>

using namespace placerec;

namespace
{
/** Points 0.1 m apart filling a box on the ground: `length` along `yaw`
 * from (x, y), `width` across, up to `height`. */
void addBox(std::vector<Eigen::Vector3f>& points, float x, float y, float yaw, float length, float width,
            float height)
{
	const float c = std::cos(yaw), s = std::sin(yaw);
	for (float u = 0; u <= length; u += 0.1f)
		for (float v = 0; v <= width; v += 0.1f)
			for (float z = 0.6f; z <= height; z += 0.4f)
				points.emplace_back(x + u * c - v * s, y + u * s + v * c, z);
}
}  // namespace

TEST(GroundClusters, TouchingPointsAreOneClusterAndACarMeasuresItsLengthAtAnyAngle)
{
	std::vector<Eigen::Vector3f> points;
	addBox(points, 0, 0, 0, 4.5f, 1.8f, 1.5f);  // a car along x
	const size_t car = points.size();
	addBox(points, 10, 10, float(M_PI / 4), 4.5f, 1.8f, 1.5f);  // the same car at 45 degrees
	const size_t turned = points.size();
	addBox(points, -20, -10, 0, 20.0f, 0.4f, 1.6f);  // a hedge
	addBox(points, 30, 0, 0, 0.2f, 0.2f, 6.0f);      // a pole

	const std::vector<GroundCluster> clusters = groundClusters(points, 0.5);
	ASSERT_EQ(clusters.size(), 4u);
	// In the order of their first members, each member once.
	EXPECT_EQ(clusters[0].members.front(), 0u);
	EXPECT_EQ(clusters[0].members.size(), car);
	EXPECT_EQ(clusters[1].members.size(), turned - car);
	size_t all = 0;
	for (const auto& c : clusters) all += c.members.size();
	EXPECT_EQ(all, points.size());

	const double diagonal = std::hypot(4.5, 1.8);
	EXPECT_NEAR(clusters[0].across_m, diagonal, 0.05);
	EXPECT_NEAR(clusters[1].across_m, diagonal, 0.05);
	EXPECT_NEAR(clusters[2].across_m, std::hypot(20.0, 0.4), 0.15);  // 0.1 m steps of a float
	EXPECT_NEAR(clusters[3].top_m, 5.8, 0.01);

	MovableSize movable;
	EXPECT_FALSE(movable.fits(clusters[0])) << "zero length: nothing is movable";
	movable.length_m = 6.0;
	movable.height_m = 2.2;
	EXPECT_TRUE(movable.fits(clusters[0]));
	EXPECT_TRUE(movable.fits(clusters[1]));
	EXPECT_FALSE(movable.fits(clusters[2])) << "longer than a car";
	EXPECT_FALSE(movable.fits(clusters[3])) << "higher than a person";
}

TEST(GroundClusters, TwoCarsAGapApartAreTwoAndNoPointsNoClusters)
{
	EXPECT_TRUE(groundClusters({}, 0.5).empty());
	std::vector<Eigen::Vector3f> points;
	addBox(points, 0, 0, 0, 4.5f, 1.8f, 1.5f);
	addBox(points, 5.6f, 0, 0, 4.5f, 1.8f, 1.5f);  // 1.1 m behind it: two cells between
	EXPECT_EQ(groundClusters(points, 0.5).size(), 2u);
	addBox(points, 4.6f, 0, 0, 0.9f, 1.8f, 1.5f);  // a third thing closing the gap
	EXPECT_EQ(groundClusters(points, 0.5).size(), 1u);
}
