/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/features/VdLsdExtractor.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/RigidTransform.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/KittiFiles.h>
#include <placerec/io/TumFile.h>

#include <Eigen/Geometry>
#include <random>

#include "TestData.h"
#include "KeypointRepeatability.h"

using namespace placerec;
using placerec::test::dataPath;

namespace
{
/** A scene with exact geometry: a ground plane, a box and a pole, sampled
 * with a little noise. */
std::vector<Eigen::Vector3f> syntheticScene(uint64_t seed, bool with_objects = true)
{
	std::mt19937_64 rng(seed);
	std::uniform_real_distribution<float> u(0.f, 1.f);
	std::normal_distribution<float> noise(0.f, 0.005f);
	std::vector<Eigen::Vector3f> pts;
	for (int i = 0; i < 8000; i++) pts.emplace_back(-6 + 12 * u(rng), -6 + 12 * u(rng), noise(rng));  // ground
	if (!with_objects) return pts;
	// A 2 x 3 x 1.5 m box at (4, 2): its five visible faces.
	for (int i = 0; i < 7000; i++)
	{
		const float a = u(rng), b = u(rng);
		switch (i % 5)
		{
			case 0: pts.emplace_back(3 + 2 * a, 0.5f + 3 * b, 1.5f); break;
			case 1: pts.emplace_back(3, 0.5f + 3 * a, 1.5f * b); break;
			case 2: pts.emplace_back(5, 0.5f + 3 * a, 1.5f * b); break;
			case 3: pts.emplace_back(3 + 2 * a, 0.5f, 1.5f * b); break;
			default: pts.emplace_back(3 + 2 * a, 3.5f, 1.5f * b); break;
		}
	}
	// A pole, 0.1 m radius, 4 m high, at (-3, -4).
	for (int i = 0; i < 1500; i++)
	{
		const float t = 2 * float(M_PI) * u(rng);
		pts.emplace_back(-3 + 0.1f * std::cos(t), -4 + 0.1f * std::sin(t), 4 * u(rng));
	}
	for (auto& p : pts) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
	return pts;
}

VdLsdOptions unthinned()
{
	VdLsdOptions o;
	o.voxel_size_m = 0;	 // voxels do not move with the scan: off for invariance
	o.support_radius_m = 0.6;
	return o;
}

/** Mean distance from each descriptor of a to its nearest in b. */
double meanNearest(const VdLsdFeatures& a, const VdLsdFeatures& b)
{
	double sum = 0;
	for (Eigen::Index i = 0; i < a.descriptors.rows(); i++)
		sum += std::sqrt((b.descriptors.rowwise() - a.descriptors.row(i)).rowwise().squaredNorm().minCoeff());
	return sum / double(a.descriptors.rows());
}
}  // namespace

TEST(VdLsdExtractor, DefaultDescriptorIsThePapersSixPropertiesTwoBinsLength64)
{
	const VdLsdExtractor x{VdLsdOptions{}};
	EXPECT_EQ(x.descriptorLength(), 64u);
	EXPECT_EQ(VdLsdExtractor::propertyNames().size(), 22u);
	VdLsdOptions o;
	o.properties = "pos_xyz,rot_33,disp_l1";
	o.bins = 4;
	EXPECT_EQ(VdLsdExtractor(o).descriptorLength(), 64u);
	o.properties = "pos_q";
	EXPECT_THROW(VdLsdExtractor{o}, std::invalid_argument);
}

TEST(VdLsdExtractor, VerificationDescriptorIsItsOwnHistogramOfTheSamePoints)
{
	const VdLsdExtractor x{VdLsdOptions{}};
	EXPECT_EQ(x.verificationDescriptorLength(), 243u) << "five properties, three bins each";
	const auto scene = syntheticScene(3);
	const VdLsdFeatures words = x.extract(scene);
	const VdLsdFeatures both = x.extract(scene, VdLsdDescriptors::WordsAndVerification);
	ASSERT_GT(both.size(), 5u);
	EXPECT_EQ(words.verification_descriptors.rows(), 0) << "not asked for";
	EXPECT_EQ(both.descriptors, words.descriptors) << "the words' descriptors do not change";
	ASSERT_EQ(both.verification_descriptors.rows(), Eigen::Index(both.size()));
	ASSERT_EQ(both.verification_descriptors.cols(), 243);
	for (Eigen::Index i = 0; i < both.verification_descriptors.rows(); i++)
	{
		EXPECT_NEAR(both.verification_descriptors.row(i).sum(), 1.f, 1e-5f);
		EXPECT_GE(both.verification_descriptors.row(i).minCoeff(), 0.f);
	}
	// None, or the words' own layout: the words' descriptor verifies.
	for (const std::string& same : {std::string(), VdLsdOptions{}.properties})
	{
		VdLsdOptions o;
		o.verification_properties = same;
		o.verification_bins = o.bins;
		const VdLsdExtractor y(o);
		EXPECT_EQ(y.verificationDescriptorLength(), 64u);
		EXPECT_EQ(y.extract(scene, VdLsdDescriptors::WordsAndVerification).verification_descriptors.rows(), 0);
	}
	VdLsdOptions bad;
	bad.verification_properties = "pos_q";
	EXPECT_THROW(VdLsdExtractor{bad}, std::invalid_argument);
}

TEST(VdLsdExtractor, RigidMotionIncludingAHalfTurnLeavesDescriptorsUnchanged)
{
	const auto scene = syntheticScene(1);
	const VdLsdExtractor x(unthinned());
	const VdLsdFeatures a = x.extract(scene, VdLsdDescriptors::WordsAndVerification);
	ASSERT_GT(a.size(), 5u);

	for (const double yaw : {M_PI, 0.7})
	{
		const Eigen::Affine3f T = Eigen::Translation3f(12.f, -3.f, 0.4f) *
			Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(0.05f, Eigen::Vector3f::UnitX());
		std::vector<Eigen::Vector3f> moved;
		for (const auto& p : scene) moved.push_back(T * p);
		const VdLsdFeatures b = x.extract(moved, VdLsdDescriptors::WordsAndVerification);
		ASSERT_EQ(b.size(), a.size()) << "the same salient points";
		// Corresponding points: the same positions after the motion; then the
		// same descriptors (tolerance: float rounding of the neighbourhoods).
		for (size_t i = 0; i < a.size(); i++)
		{
			size_t best = 0;
			for (size_t j = 1; j < b.size(); j++)
				if ((b.positions[j] - T * a.positions[i]).norm() < (b.positions[best] - T * a.positions[i]).norm()) best = j;
			ASSERT_LT((b.positions[best] - T * a.positions[i]).norm(), 1e-3f);
			EXPECT_LT((b.descriptors.row(Eigen::Index(best)) - a.descriptors.row(Eigen::Index(i))).norm(), 1e-4f)
				<< "salient point " << i << " yaw " << yaw;
			EXPECT_LT((b.verification_descriptors.row(Eigen::Index(best)) -
					   a.verification_descriptors.row(Eigen::Index(i))).norm(), 1e-4f)
				<< "salient point " << i << " yaw " << yaw << ", verification descriptor";
		}
	}
}

TEST(VdLsdExtractor, FlatSurfacesGiveNoSalientPoints)
{
	const VdLsdExtractor x(unthinned());
	EXPECT_EQ(x.extract(syntheticScene(2, false)).size(), 0u) << "a plane alone";
	// With the box and the pole: salient points only at edges and on the pole,
	// never in the middle of a face or of the ground.
	const VdLsdFeatures f = x.extract(syntheticScene(2));
	ASSERT_GT(f.size(), 0u);
	for (const auto& p : f.positions)
	{
		const bool on_pole = (p.head<2>() - Eigen::Vector2f(-3, -4)).norm() < 0.5f;
		const float to_x_edge = std::min(std::abs(p.x() - 3), std::abs(p.x() - 5));
		const float to_y_edge = std::min(std::abs(p.y() - 0.5f), std::abs(p.y() - 3.5f));
		const float to_z_edge = std::min(std::abs(p.z()), std::abs(p.z() - 1.5f));
		const int near_edges = (to_x_edge < 0.6f) + (to_y_edge < 0.6f) + (to_z_edge < 0.6f);
		const bool near_box = p.x() > 2.4f && p.x() < 5.6f && p.y() > -0.1f && p.y() < 4.1f;
		EXPECT_TRUE(on_pole || (near_box && near_edges >= 2)) << "salient point on a flat part at " << p.transpose();
	}
}

TEST(VdLsdExtractor, KittiSamePlaceDescriptorsAreCloserThanOtherPlaces)
{
	const VdLsdExtractor x{VdLsdOptions{}};
	std::vector<VdLsdFeatures> f;
	for (const char* n : {"000094", "000095", "000198", "000199"})
	{
		f.push_back(x.extract(readKittiBin(dataPath(std::string("kitti00/velodyne/") + n + ".bin")).points_sensor));
		ASSERT_GT(f.back().size(), 100u) << n;
	}
	const double d94_95 = meanNearest(f[0], f[1]), d94_198 = meanNearest(f[0], f[2]), d94_199 = meanNearest(f[0], f[3]);
	const double d198_199 = meanNearest(f[2], f[3]), d198_94 = meanNearest(f[2], f[0]), d198_95 = meanNearest(f[2], f[1]);
	std::printf("94->95 %.5f  94->198 %.5f  94->199 %.5f | 198->199 %.5f  198->94 %.5f  198->95 %.5f\n", d94_95,
				d94_198, d94_199, d198_199, d198_94, d198_95);
	EXPECT_LT(d94_95, d94_198);
	EXPECT_LT(d94_95, d94_199);
	EXPECT_LT(d198_199, d198_94);
	EXPECT_LT(d198_199, d198_95);
}

namespace
{
/** Of the query's salient points that the match has within 0.5 m under the
 * true motion, the share whose nearest descriptor (rows of qd, md) is such a
 * point. */
double nearestIsTheSamePoint(
	const VdLsdFeatures& q, const Eigen::MatrixXf& qd, const VdLsdFeatures& m, const Eigen::MatrixXf& md,
	const Eigen::Isometry3d& T_match_query)
{
	auto located = [](const VdLsdFeatures& f, const Eigen::MatrixXf& d)
	{
		LocatedFeatures l;
		l.positions = f.positions;
		l.descriptors = d;
		return l;
	};
	const KeypointRepeatability r = keypointRepeatability(located(q, qd), located(m, md), {}, T_match_query, 0.5);
	EXPECT_GT(r.repeated, 50u);
	return double(r.nearest_is_same) / double(std::max<size_t>(r.repeated, 1));
}
}  // namespace

// Matching two views' points needs a descriptor that tells a point from
// its neighbours; the words' coarse one quantises robustly but does not.
TEST(VdLsdExtractor, VerificationDescriptorsFindTheSamePointOfARealSceneMoreOften)
{
	const VdLsdExtractor x{VdLsdOptions{}};
	const Trajectory gt = readTumTrajectory(
		std::string(PLACEREC_BIN_DIR) + "/../share/placerec/sample/kitti00_4frames_ground_truth.txt");
	const char* names[] = {"000094", "000095", "000198", "000199"};
	for (const auto& [a, b] : {std::pair{0, 1}, std::pair{2, 3}})
	{
		auto features = [&](int k)
		{
			return x.extract(readKittiBin(dataPath(std::string("kitti00/velodyne/") + names[k] + ".bin")).points_sensor,
							 VdLsdDescriptors::WordsAndVerification);
		};
		const VdLsdFeatures q = features(a), m = features(b);
		const mrpt::poses::CPose3D pq(gt.poses().at(size_t(a)).pose), pm(gt.poses().at(size_t(b)).pose);
		const Eigen::Isometry3d T = toIsometry((pq - pm).asTPose());
		const double words = nearestIsTheSamePoint(q, q.descriptors, m, m.descriptors, T);
		const double verification =
			nearestIsTheSamePoint(q, q.verification_descriptors, m, m.verification_descriptors, T);
		std::printf("%s -> %s: nearest descriptor the same point, words %.3f, verification %.3f\n", names[a],
					names[b], words, verification);
		EXPECT_GT(verification, 1.2 * words) << names[a];
	}
}

TEST(VdLsdExtractor, EmptyAndNonFiniteScansGiveNoFeatures)
{
	const VdLsdExtractor x{VdLsdOptions{}};
	EXPECT_EQ(x.extract({}).size(), 0u);
	const float nan = std::numeric_limits<float>::quiet_NaN();
	const VdLsdFeatures f = x.extract(std::vector<Eigen::Vector3f>(1000, Eigen::Vector3f(nan, 0, 1)));
	EXPECT_EQ(f.size(), 0u);
	EXPECT_EQ(f.descriptors.cols(), 64);
}
