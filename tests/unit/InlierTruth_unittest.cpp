/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>

#include "ForwardCamera.h"
#include "InlierTruth.h"

using namespace placerec;

namespace
{
/** The simulator's left camera, 1.2 m ahead of and 1.7 m above the
 * vehicle's origin. */
PinholeCamera forwardCamera() { return test::forwardCamera({1.2, 0.12, 1.7}); }

Eigen::Vector2f pixelOf(const PinholeCamera& c, const Eigen::Vector3d& vehicle_point)
{
	const Eigen::Vector3d p = Eigen::Isometry3d(c.T_vehicle_camera).inverse() * vehicle_point;
	return Eigen::Vector2f(float(c.fx * p.x() / p.z() + c.cx), float(c.fy * p.y() / p.z() + c.cy));
}

/** Adds a located feature seen at `vehicle_point`, placed at `stated` (its
 * triangulated position, right or wrong). */
void add(LocatedFeatures& f, const Eigen::Vector3d& vehicle_point, const Eigen::Vector3d& stated)
{
	f.positions.push_back(stated.cast<float>());
	f.pixels.push_back(pixelOf(*f.camera, vehicle_point));
}
}  // namespace

// Exact scene points against the truth they were made with: each class
// from its construction.
TEST(InlierTruth, ClassifiesEachMatchByWhatItIsOfTheScene)
{
	LocatedFeatures q, m;
	q.camera = m.camera = forwardCamera();
	// The query 3.6 m behind the match, turned 2 degrees.
	const Eigen::Isometry3d T_match_query =
		Eigen::Translation3d(-3.6, 0.2, 0.0) * Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitZ());
	std::vector<std::pair<size_t, size_t>> pairs;
	const std::vector<Eigen::Vector3d> scene_in_query{{20, 3, -1.6}, {35, -6, 2.0}, {14, 1, -1.7}, {50, 8, 4}};
	for (const Eigen::Vector3d& X : scene_in_query)
	{
		const Eigen::Vector3d Xm = T_match_query * X;
		// 0: both depths right. 1: the match's depth doubled (the query's
		// still lands on it). 2: both doubled along their rays.
		// 3: the match's keypoint another point, 3 m to the side.
		const Eigen::Vector3d cq = Eigen::Vector3d(q.camera->T_vehicle_camera.block<3, 1>(0, 3));
		add(q, X, pairs.size() == 2 ? cq + 2 * (X - cq) : X);
		if (pairs.size() == 3)
			add(m, Xm + Eigen::Vector3d(0, 3, 0), Xm + Eigen::Vector3d(0, 3, 0));
		else
			add(m, Xm, pairs.size() >= 1 ? cq + 2 * (Xm - cq) : Xm);
		pairs.emplace_back(pairs.size(), pairs.size());
	}
	const auto classes = classifyAgainstTruth(q, m, pairs, T_match_query);
	ASSERT_EQ(classes.size(), 4u);
	EXPECT_EQ(classes[0], InlierTruth::Reprojects);
	EXPECT_EQ(classes[1], InlierTruth::Reprojects);
	EXPECT_EQ(classes[2], InlierTruth::OnEpipolarLine);
	EXPECT_EQ(classes[3], InlierTruth::Wrong);
	// Straight along the road, 3.6 m apart: against a truth 3.5 m farther
	// on, an exact match is on its epipolar line (the camera looks along
	// the road) but not at its point.
	LocatedFeatures q2, m2;
	q2.camera = m2.camera = forwardCamera();
	const Eigen::Isometry3d ahead(Eigen::Translation3d(-3.6, 0, 0));
	add(q2, scene_in_query[0], scene_in_query[0]);
	add(m2, ahead * scene_in_query[0], ahead * scene_in_query[0]);
	EXPECT_EQ(classifyAgainstTruth(q2, m2, {{0, 0}}, ahead)[0], InlierTruth::Reprojects);
	const Eigen::Isometry3d slid(Eigen::Translation3d(-7.1, 0, 0));
	EXPECT_EQ(classifyAgainstTruth(q2, m2, {{0, 0}}, slid)[0], InlierTruth::OnEpipolarLine);
}
