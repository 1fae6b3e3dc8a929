/* Multi-sensor place recognition (placerec). */
// Point-to-plane ICP: recovers a known transform of a synthetic street from
// a start a metre and degrees off, and reports no overlap for unrelated
// scans.
#include <gtest/gtest.h>
#include <placerec/core/SplitMix64.h>
#include <placerec/core/RigidTransform.h>
#include <placerec/verify/PreparedScanCache.h>
#include <placerec/verify/ScanRefinement.h>
#include <placerec/verify/ScanRegistration.h>

#include <thread>

using namespace placerec;

namespace
{
/** A street corner in the vehicle frame: road, two facades, a side wall
 * and poles, sampled every 0.3 m with a few centimetres of noise. */
std::vector<Eigen::Vector3f> street(uint64_t seed)
{
	SplitMix64 rng{seed};
	auto noise = [&] { return float((double(rng.below(1000001)) / 1e6 - 0.5) * 0.04); };
	std::vector<Eigen::Vector3f> pts;
	for (float x = -25; x <= 25; x += 0.3f)
		for (float y = -8; y <= 8; y += 0.3f) pts.emplace_back(x, y, -1.8f + noise());
	for (float x = -25; x <= 25; x += 0.3f)
		for (float z = -1.8f; z <= 8; z += 0.3f)
		{
			pts.emplace_back(x, 8 + noise(), z);
			if (x < 5) pts.emplace_back(x, -8 + noise(), z);
		}
	for (float y = -8; y <= 8; y += 0.3f)
		for (float z = -1.8f; z <= 4; z += 0.3f) pts.emplace_back(18 + noise(), y, z);
	for (float px : {-12.0f, -3.0f, 9.0f})
		for (float z = -1.8f; z <= 5; z += 0.3f)
			for (int a = 0; a < 8; a++)
				pts.emplace_back(px + 0.15f * std::cos(a * 0.785f), 6.5f + 0.15f * std::sin(a * 0.785f), z);
	return pts;
}

Eigen::Isometry3d pose(double x, double y, double z, double yaw, double pitch, double roll)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
				  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
					 .toRotationMatrix();
	T.translation() << x, y, z;
	return T;
}

/** The scene as seen from `T_match_query`: points in the query's frame. */
std::vector<Eigen::Vector3f> seenFrom(const std::vector<Eigen::Vector3f>& scene, const Eigen::Isometry3d& T_match_query)
{
	std::vector<Eigen::Vector3f> out;
	const Eigen::Isometry3d inv = T_match_query.inverse();
	for (const auto& p : scene) out.push_back((inv * p.cast<double>()).cast<float>());
	return out;
}

double angleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }
}  // namespace

TEST(ScanRegistration, RecoversAKnownTransformFromAPoorStart)
{
	const auto match = street(1);
	const Eigen::Isometry3d truth = pose(2.3, -0.6, 0.05, 0.12, 0.01, -0.015);
	const auto query = seenFrom(street(2), truth);
	const Eigen::Isometry3d start = truth * pose(0.8, 0.4, 0.1, 3 * M_PI / 180, 0, 0);
	const ScanRegistrationResult r = registerScans(query, match, start);
	ASSERT_TRUE(r.converged);
	const Eigen::Isometry3d err = truth.inverse() * r.T_match_query;
	EXPECT_LT(err.translation().norm(), 0.03) << err.translation().transpose();
	EXPECT_LT(angleDeg(err.linear()), 0.1);
	EXPECT_GT(r.overlap, 0.8);
	EXPECT_LT(r.rms_m, 0.03);
	EXPECT_GT(r.hessian.determinant(), 0) << "a street corner constrains all six axes";
}

// Pairing a quarter of the query's points while the pair limit shrinks
// (ScanRegistrationParams::coarse_stride, what scan refinement uses) ends
// where pairing all of them does, from a start a metre and degrees off:
// the same pose to millimetres, the same Hessian and residual (the last
// half of the iterations pairs every point).
TEST(ScanRegistration, CoarseStartEndsWhereTheFullRegistrationDoes)
{
	const auto match = street(1);
	const Eigen::Isometry3d truth = pose(2.3, -0.6, 0.05, 0.12, 0.01, -0.015);
	const auto query = seenFrom(street(2), truth);
	ASSERT_GE(query.size(), 1000u) << "the coarse pairing is for clouds of 1,000 points or more";
	const Eigen::Isometry3d start = truth * pose(0.8, 0.4, 0.1, 3 * M_PI / 180, 0, 0);
	ScanRegistrationParams coarse;
	coarse.coarse_stride = 4;
	const ScanRegistrationResult all = registerScans(query, match, start);
	const ScanRegistrationResult quarter = registerScans(query, match, start, coarse);
	ASSERT_TRUE(quarter.converged);
	const Eigen::Isometry3d apart = all.T_match_query.inverse() * quarter.T_match_query;
	EXPECT_LT(apart.translation().norm(), 0.003) << apart.translation().transpose();
	EXPECT_LT(angleDeg(apart.linear()), 0.01);
	EXPECT_NEAR(quarter.rms_m, all.rms_m, 0.002);
	EXPECT_NEAR(double(quarter.pairs), double(all.pairs), 0.01 * double(all.pairs));
	EXPECT_LT((quarter.hessian - all.hessian).norm(), 0.02 * all.hessian.norm());
	EXPECT_NEAR(quarter.overlap, all.overlap, 0.01);
}

TEST(ScanRegistration, HalfTurnIsRecoveredToo)
{
	// A revisit driven the other way: the start comes from the features.
	const auto match = street(3);
	const Eigen::Isometry3d truth = pose(1.0, 3.5, 0, M_PI - 0.05, 0, 0);
	const auto query = seenFrom(street(4), truth);
	const ScanRegistrationResult r = registerScans(query, match, truth * pose(-0.5, 0.3, 0, 0.03, 0, 0));
	const Eigen::Isometry3d err = truth.inverse() * r.T_match_query;
	EXPECT_LT(err.translation().norm(), 0.03);
	EXPECT_LT(angleDeg(err.linear()), 0.1);
}

TEST(ScanRegistration, UnrelatedScansDoNotOverlap)
{
	const auto match = street(5);
	// Another street: walls 14 m apart, a square of poles.
	std::vector<Eigen::Vector3f> other;
	for (float x = -20; x <= 20; x += 0.3f)
		for (float z = 0; z <= 6; z += 0.3f)
		{
			other.emplace_back(x, 14, z);
			other.emplace_back(x, 0, z + 0.1f * std::sin(x));
		}
	const ScanRegistrationResult r = registerScans(other, match, Eigen::Isometry3d::Identity());
	EXPECT_LT(r.overlap, 0.5) << "overlap " << r.overlap;
	EXPECT_FALSE(registerScans({}, match, Eigen::Isometry3d::Identity()).converged);
}

namespace
{
/** A straight road between two long fences (no poles, no cross walls):
 * every surface normal is vertical or across the road. */
std::vector<Eigen::Vector3f> corridor(uint64_t seed)
{
	SplitMix64 rng{seed};
	auto noise = [&] { return float((double(rng.below(1000001)) / 1e6 - 0.5) * 0.04); };
	std::vector<Eigen::Vector3f> pts;
	for (float x = -30; x <= 30; x += 0.3f)
	{
		for (float y = -6; y <= 6; y += 0.3f) pts.emplace_back(x, y, -1.8f + noise());
		for (float z = -1.8f; z <= 0; z += 0.3f)
		{
			pts.emplace_back(x, 6 + noise(), z);
			pts.emplace_back(x, -6 + noise(), z);
		}
	}
	return pts;
}
}  // namespace

TEST(ScanRefinement, ACorridorIsDegenerateAlongItsAxisAndAStreetCornerIsNot)
{
	// Along the corridor the scans can slide: the registration "succeeds"
	// from a start 8 m off, with full overlap, and pins nothing down.
	const auto match = corridor(1);
	const auto query = seenFrom(corridor(2), pose(0.5, 0.2, 0, 0.01, 0, 0));
	const ScanRegistrationResult slid = registerScans(query, match, pose(8.5, 0.2, 0, 0.01, 0, 0));
	ASSERT_TRUE(slid.converged);
	EXPECT_GT(slid.overlap, 0.8) << "overlap alone accepts the slid corridor";
	const auto [weak, direction] = weakestTranslationConstraint(slid.hessian, slid.pairs);
	EXPECT_LT(weak, 1e-3);
	EXPECT_GT(std::abs(direction.x()), 0.99) << "the weak direction is the corridor's axis: " << direction.transpose();

	const auto corner = street(1);
	const ScanRegistrationResult good =
		registerScans(seenFrom(street(2), pose(2.3, -0.6, 0, 0.1, 0, 0)), corner, pose(2.0, -0.4, 0, 0.08, 0, 0));
	const double strong = weakestTranslationConstraint(good.hessian, good.pairs).first;
	EXPECT_GT(strong, 0.02) << "the side wall at x = 18 m constrains the street's axis";

	// The refinement refuses the slid corridor once a constraint is required,
	// and accepts the corner.
	VerificationOptions o;
	o.scan_min_constraint = 0.01;
	o.scan_min_structure_overlap = 0;  // the fences are under the structure height: degeneracy alone here
	VerificationResult v;
	v.accepted = true;
	v.T_match_query = toTPose(pose(8.5, 0.2, 0, 0.01, 0, 0));
	const ScanRefinementResult r = refineWithScanRegistration(v, query, match, o);
	EXPECT_EQ(r.check, ScanCheck::Degenerate);
	EXPECT_FALSE(v.accepted);
	EXPECT_NE(v.reason.find("degenerate"), std::string::npos) << v.reason;
	VerificationResult c;
	c.accepted = true;
	c.T_match_query = toTPose(pose(2.0, -0.4, 0, 0.08, 0, 0));
	EXPECT_EQ(refineWithScanRegistration(c, seenFrom(street(2), pose(2.3, -0.6, 0, 0.1, 0, 0)), corner, o).check,
			  ScanCheck::Refined);
	EXPECT_TRUE(c.accepted);
	EXPECT_NE(c.reason.find("scan-refined"), std::string::npos) << c.reason;
}

TEST(ScanRefinement, AStreetWhoseStructureDiffersIsRefusedThoughItsRoadOverlaps)
{
	// The same road, but the walls and poles of another street: the road
	// alone overlaps, the structure above it does not.
	const auto match = street(1);
	std::vector<Eigen::Vector3f> other;
	for (const auto& p : seenFrom(street(2), pose(0.5, 0, 0, 0, 0, 0)))
		if (p.z() < 0.5) other.push_back(p);
	for (float x = -25; x <= 25; x += 0.3f)
		for (float z = 0.6f; z <= 6; z += 0.3f) other.emplace_back(x, 3.0f + 0.4f * std::sin(x), z);
	VerificationOptions o;
	VerificationResult v;
	v.accepted = true;
	v.T_match_query = toTPose(pose(0.5, 0, 0, 0, 0, 0));
	const ScanRefinementResult r = refineWithScanRegistration(v, other, match, o);
	EXPECT_EQ(r.check, ScanCheck::NoOverlap) << v.reason;
	EXPECT_LT(r.structure_overlap, o.scan_min_structure_overlap);
	EXPECT_FALSE(v.accepted);
	EXPECT_NE(v.reason.find("scenes differ"), std::string::npos) << v.reason;

	VerificationResult same;
	same.accepted = true;
	same.T_match_query = toTPose(pose(0.5, 0, 0, 0, 0, 0));
	const ScanRefinementResult ok = refineWithScanRegistration(same, seenFrom(street(2), pose(0.5, 0, 0, 0, 0, 0)), match, o);
	EXPECT_EQ(ok.check, ScanCheck::Refined) << same.reason;
	EXPECT_GT(ok.structure_overlap, 0.8);
}

TEST(ScanRegistration, FarStructureSampledAtOtherSpotsStillOverlaps)
{
	// The street corner plus a wall of trees 70 m out (a tenth of the
	// structure points), which each scan samples every 0.6 m (0.5 degrees
	// at 70 m) at spots half a spacing apart: with a fixed 0.4 m, none of
	// the far structure overlaps; with the lidar's sample spacing all of it
	// does. Structure that is not there at all still does not.
	auto withFarRow = [](std::vector<Eigen::Vector3f> pts, float phase) {
		for (float y = -20 + phase; y <= 20; y += 0.6f)
			for (float z = 0.6f + phase; z <= 8; z += 0.6f) pts.emplace_back(70.f, y, z);
		return pts;
	};
	const auto match = withFarRow(street(1), 0.0f), query = withFarRow(street(2), 0.3f);
	ScanRegistrationParams fixed, spaced;
	spaced.structure_spacing_rad = 0.5 * M_PI / 180;
	const auto a = registerScans(query, match, pose(0.1, 0, 0, 0, 0, 0), fixed);
	const auto b = registerScans(query, match, pose(0.1, 0, 0, 0, 0, 0), spaced);
	std::printf("structure overlap with a far row: %.2f at 0.4 m, %.2f at the sample spacing\n", a.structure_overlap,
				b.structure_overlap);
	EXPECT_LT(a.structure_overlap, 0.93);
	EXPECT_GT(b.structure_overlap, 0.98);
	EXPECT_DOUBLE_EQ(a.overlap, b.overlap);	 // the whole-scan overlap keeps its fixed distance
	const auto c = registerScans(street(2), withFarRow(street(1), 0.0f), pose(0.1, 0, 0, 0, 0, 0), spaced);
	const auto d = registerScans(withFarRow(street(2), 0.3f), street(1), pose(0.1, 0, 0, 0, 0, 0), spaced);
	EXPECT_GT(c.structure_overlap, 0.98);  // the query's structure is all in the match
	EXPECT_LT(d.structure_overlap, 0.93) << "a far row the match does not have";
}

namespace
{
/** A straight country road between hedges (2 m high, 5 m either side of
 * the road's axis) lined by trees at `tree_x`: the hedges pin the road
 * across, the trees along it. */
std::vector<Eigen::Vector3f> avenue(uint64_t seed, const std::vector<float>& tree_x)
{
	SplitMix64 rng{seed};
	auto noise = [&] { return float((double(rng.below(1000001)) / 1e6 - 0.5) * 0.04); };
	std::vector<Eigen::Vector3f> pts;
	for (float x = -40; x <= 40; x += 0.3f)
	{
		for (float y = -5; y <= 5; y += 0.3f) pts.emplace_back(x, y, noise());
		for (float z = 0; z <= 2; z += 0.3f)
		{
			pts.emplace_back(x, 5 + noise(), z);
			pts.emplace_back(x, -5 + noise(), z);
		}
	}
	for (float tx : tree_x)
		for (float z = 0; z <= 4; z += 0.3f)
			for (int a = 0; a < 8; a++)
				pts.emplace_back(tx + 0.3f * std::cos(a * 0.785f), 6.5f + 0.3f * std::sin(a * 0.785f), z);
	return pts;
}
}  // namespace

TEST(ScanRefinement, ARoadWhoseTreesRepeatIsAmbiguousAlongIt)
{
	// Trees every 6.3 m: the features matched the wrong tree, and ICP from
	// there converges one tree along with every check passed, the
	// point-to-plane information included (the trees constrain the road's
	// axis locally). Restarted from the pose slid along the road, ICP finds
	// the true pose, whose structure overlaps as well: ambiguous.
	std::vector<float> every;
	for (float x = -37.8f; x <= 38; x += 6.3f) every.push_back(x);
	const auto match = avenue(1, every);
	const Eigen::Isometry3d truth = pose(0.5, 0.1, 0, 0.01, 0, 0);
	const auto query = seenFrom(avenue(2, every), truth);
	const Eigen::Isometry3d wrong = Eigen::Translation3d(6.3, 0, 0) * truth;

	VerificationOptions o;
	o.scan_rival_search_m = 0;
	VerificationResult slid;
	slid.accepted = true;
	slid.T_match_query = toTPose(wrong);
	const ScanRefinementResult unchecked = refineWithScanRegistration(slid, query, match, o);
	ASSERT_EQ(unchecked.check, ScanCheck::Refined) << slid.reason;
	EXPECT_GT((toIsometry(slid.T_match_query).translation() - truth.translation()).norm(), 5.0)
		<< "without the slide rivals the loop is accepted a tree off";
	EXPECT_GT(unchecked.weakest_constraint, VerificationOptions().scan_min_constraint);

	o = VerificationOptions();
	VerificationResult v;
	v.accepted = true;
	v.T_match_query = toTPose(wrong);
	const ScanRefinementResult r = refineWithScanRegistration(v, query, match, o);
	EXPECT_EQ(r.check, ScanCheck::Degenerate) << v.reason;
	EXPECT_FALSE(v.accepted);
	EXPECT_NE(v.reason.find("ambiguous along the road"), std::string::npos) << v.reason;
	ASSERT_TRUE(r.slide_rival.found);
	EXPECT_NEAR(r.slide_rival.distance_m, 6.3, 0.3);
	EXPECT_GE(r.slide_rival.structure_overlap, r.structure_overlap - o.scan_rival_margin);

	// Trees at irregular spots pin the road down: the true pose from a
	// start half a metre off is refined, its rivals overlap far less.
	const std::vector<float> irregular = {-33.0f, -21.5f, -17.0f, -4.2f, 3.1f, 11.8f, 14.0f, 26.5f, 35.0f};
	const auto unique_match = avenue(1, irregular);
	const auto unique_query = seenFrom(avenue(2, irregular), truth);
	VerificationResult u;
	u.accepted = true;
	u.T_match_query = toTPose(Eigen::Translation3d(0.5, 0, 0) * truth);
	const ScanRefinementResult ok = refineWithScanRegistration(u, unique_query, unique_match, o);
	EXPECT_EQ(ok.check, ScanCheck::Refined) << u.reason;
	EXPECT_TRUE(u.accepted);
	EXPECT_LT((toIsometry(u.T_match_query).translation() - truth.translation()).norm(), 0.05);
	if (ok.slide_rival.found) EXPECT_LT(ok.slide_rival.structure_overlap, ok.structure_overlap - o.scan_rival_margin);
}

// Features that put the query at the match's very spot while the scans,
// aligned, put it metres away matched the sensor's sampling pattern (rings
// on a uniform hedge), not the place: the scans' checks decide. Features
// off by as much but not at zero still make the scans disagree, and so does
// a turn beyond the rotation limit, sensor-bound or not.
TEST(ScanRefinement, SensorBoundFeaturesAreOverruledByTheScansAndOthersAreNot)
{
	// The street corner: its side wall pins the road's axis down.
	const auto match = street(1);
	const Eigen::Isometry3d truth = pose(2.4, 0.1, 0, 0.01, 0, 0);
	const auto query = seenFrom(street(2), truth);
	auto refined = [&](const Eigen::Isometry3d& features, const VerificationOptions& o, VerificationResult& v) {
		v = VerificationResult();
		v.accepted = true;
		v.T_match_query = toTPose(features);
		return refineWithScanRegistration(v, query, match, o);
	};
	// Corrections up to 1.5 m agree (within ICP's reach of the truth).
	VerificationOptions o;
	o.scan_max_correction_m = 1.5;
	VerificationResult v;
	const ScanRefinementResult bound = refined(pose(0.2, 0, 0, 0, 0, 0), o, v);
	ASSERT_EQ(bound.check, ScanCheck::Refined) << v.reason;
	EXPECT_TRUE(v.accepted);
	EXPECT_TRUE(bound.features_overruled);
	EXPECT_NE(v.reason.find("sensor-bound"), std::string::npos) << v.reason;
	EXPECT_LT((toIsometry(v.T_match_query).translation() - truth.translation()).norm(), 0.05);

	VerificationOptions off = o;
	off.scan_sensor_bound_m = 0;
	EXPECT_EQ(refined(pose(0.2, 0, 0, 0, 0, 0), off, v).check, ScanCheck::Disagrees) << v.reason;
	EXPECT_FALSE(v.accepted);

	// 0.8 m out (not at zero) and 1.6 m from the truth: the features say
	// where, and the scans disagree.
	const ScanRefinementResult placed = refined(pose(0.8, 0.1, 0, 0.01, 0, 0), o, v);
	EXPECT_EQ(placed.check, ScanCheck::Disagrees) << v.reason;
	EXPECT_FALSE(placed.features_overruled);
	EXPECT_FALSE(v.accepted);

	// At zero but turned 8 degrees from the truth: the rotation limit holds.
	EXPECT_EQ(refined(pose(0.2, 0, 0, 0.01 + 8 * M_PI / 180, 0, 0), o, v).check, ScanCheck::Disagrees) << v.reason;
	EXPECT_FALSE(v.accepted);
}

TEST(ScanRefinement, RegistrationCloudTakesTheLocalMapOnlyWhenAsked)
{
	LidarCloud scan;
	scan.sensor_pose_on_vehicle = mrpt::math::TPose3D(0.2, 0, 2.0, 0, 0, 0);
	scan.points_sensor = {{1, 0, 0}, {2, 0, 0}};
	scan.neighbour_points_sensor = {{10, 5, -1}};
	const auto alone = registrationCloud(scan, 0.3);
	const auto mapped = registrationCloud(scan, 0.3, true);
	ASSERT_EQ(alone.size(), 2u);
	ASSERT_EQ(mapped.size(), 3u);
	// In the vehicle frame: the sensor is 0.2 m ahead and 2 m up.
	bool found = false;
	for (const auto& p : mapped) found |= (p - Eigen::Vector3f(10.2f, 5, 1)).norm() < 0.15f;
	EXPECT_TRUE(found);
}

// The loop detector refines against its places' cached prepared scans: a
// cached one must register exactly as one prepared for the refinement.
TEST(PreparedScanCache, ACachedScanRefinesExactlyAsAFreshOne)
{
	VerificationOptions o;
	const auto match = std::make_shared<RegistrationScan>();
	match->points = street(1);
	const auto query = seenFrom(street(2), pose(2.3, -0.6, 0, 0.1, 0, 0));
	VerificationResult fresh, cached;
	fresh.accepted = cached.accepted = true;
	fresh.T_match_query = cached.T_match_query = toTPose(pose(2.0, -0.4, 0, 0.08, 0, 0));
	const ScanRefinementResult a = refineWithScanRegistration(fresh, query, *match, o);
	PreparedScanCache cache(4, refinementParams(o));
	const auto prepared = cache.get(5, match);
	const ScanRefinementResult b = refineWithScanRegistration(cached, query, *match, *prepared, o);
	ASSERT_EQ(a.check, ScanCheck::Refined) << fresh.reason;
	EXPECT_EQ(b.check, a.check);
	EXPECT_EQ(cached.reason, fresh.reason);
	EXPECT_EQ(toIsometry(cached.T_match_query).matrix(), toIsometry(fresh.T_match_query).matrix());
	EXPECT_EQ(cached.information, fresh.information);
	EXPECT_EQ(b.overlap, a.overlap);
	EXPECT_EQ(b.weakest_constraint, a.weakest_constraint);
	// The same place again is the same prepared scan.
	EXPECT_EQ(cache.get(5, match).get(), prepared.get());
	EXPECT_EQ(cache.prepared(), 1u);
}

TEST(PreparedScanCache, KeepsTheMostRecentlyUsedPlacesAndPreparesEachOnceAcrossThreads)
{
	VerificationOptions o;
	PreparedScanCache cache(2, refinementParams(o));
	std::vector<std::shared_ptr<RegistrationScan>> scans;
	for (uint64_t seed = 1; seed <= 3; seed++)
	{
		scans.push_back(std::make_shared<RegistrationScan>());
		scans.back()->points = street(seed);
	}
	const PreparedScan* first = cache.get(1, scans[0]).get();
	cache.get(2, scans[1]);
	EXPECT_EQ(cache.get(1, scans[0]).get(), first);  // 1 used last: 2 leaves next
	cache.get(3, scans[2]);
	EXPECT_EQ(cache.size(), 2u);
	EXPECT_EQ(cache.prepared(), 3u);
	EXPECT_EQ(cache.get(1, scans[0]).get(), first);
	EXPECT_EQ(cache.prepared(), 3u);
	cache.get(2, scans[1]);
	EXPECT_EQ(cache.prepared(), 4u) << "place 2 was the least recently used";
	// Two streams asking for a new place at once prepare it once.
	std::vector<std::thread> threads;
	std::vector<const PreparedScan*> got(4);
	for (size_t t = 0; t < got.size(); t++)
		threads.emplace_back([&, t] { got[t] = cache.get(9, scans[2]).get(); });
	for (auto& t : threads) t.join();
	EXPECT_EQ(cache.prepared(), 5u);
	for (const PreparedScan* p : got) EXPECT_EQ(p, got[0]);
	// A prepared scan outlives its eviction while a refinement holds it.
	const auto held = cache.get(1, scans[0]);
	cache.get(2, scans[1]);
	cache.get(3, scans[2]);
	EXPECT_GT(held->overlapAt(scans[0]->points, Eigen::Isometry3d::Identity()).overlap, 0.99);
}
