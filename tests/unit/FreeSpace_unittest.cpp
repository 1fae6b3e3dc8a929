/* Multi-sensor place recognition (placerec). */
// The free-space check on scans ray-cast in a street: a scan of the same
// street aligned at the true pose leaves its poles where the match's rays
// ended, the same street with its poles elsewhere (a repeated street) puts
// them where the match saw through to the facades; occluded and unseen
// space is no conflict.
#include <gtest/gtest.h>
#include <placerec/verify/FreeSpace.h>
#include <placerec/verify/ScanRefinement.h>

#include <cmath>
#include <limits>
#include <optional>

using namespace placerec;

namespace
{
/** A straight street in world coordinates: road at z = 0, facades at
 * y = +-8 up to 9 m, poles of radius 0.2 m and 5 m high on the kerb. */
struct Street
{
	std::vector<float> pole_x;
	float pole_y = 6.0f;
	float pole_radius = 0.2f;
	/** A facade across the street's end at x = end_x (none when 0): what
	 * tells registration where along the street it is. */
	float end_x = 0.0f;
	/** Poles on the far kerb (y = -pole_y). */
	std::vector<float> far_pole_x = {};
	/** Axis-aligned boxes standing on the road: centre x, y, half length
	 * and width, height (parked cars, a hedge). */
	struct Block
	{
		float x, y, half_x, half_y, height;
	};
	std::vector<Block> blocks = {};

	std::optional<Eigen::Vector3f> cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const
	{
		float best = 80.0f;
		if (d.z() < -1e-6f) best = std::min(best, -o.z() / d.z());
		for (float wall : {-8.0f, 8.0f})
			if (std::abs(d.y()) > 1e-6f)
			{
				const float t = (wall - o.y()) / d.y();
				if (t > 0 && o.z() + t * d.z() < 9.0f) best = std::min(best, t);
			}
		if (end_x != 0.0f && std::abs(d.x()) > 1e-6f)
		{
			const float t = (end_x - o.x()) / d.x();
			if (t > 0 && o.z() + t * d.z() < 9.0f) best = std::min(best, t);
		}
		auto poles = [&](float px, float py) {
			// |o + t d - c| = r in the horizontal plane.
			const Eigen::Vector2f oc(o.x() - px, o.y() - py), dh(d.x(), d.y());
			const float a = dh.squaredNorm(), b = 2 * oc.dot(dh), c = oc.squaredNorm() - pole_radius * pole_radius;
			const float disc = b * b - 4 * a * c;
			if (a < 1e-9f || disc < 0) return;
			const float t = (-b - std::sqrt(disc)) / (2 * a);
			if (t > 0 && o.z() + t * d.z() < 5.0f) best = std::min(best, t);
		};
		for (const Block& b : blocks)
		{
			// Slabs: the entry distance into the box, if the ray meets it.
			float t0 = 0, t1 = 1e9f;
			const float lo[3] = {b.x - b.half_x, b.y - b.half_y, 0}, hi[3] = {b.x + b.half_x, b.y + b.half_y, b.height};
			bool miss = false;
			for (int a = 0; a < 3 && !miss; a++)
			{
				if (std::abs(d[a]) < 1e-9f)
				{
					miss = o[a] < lo[a] || o[a] > hi[a];
					continue;
				}
				float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
				if (ta > tb) std::swap(ta, tb);
				t0 = std::max(t0, ta), t1 = std::min(t1, tb);
				miss = t0 > t1;
			}
			if (!miss && t0 > 0) best = std::min(best, t0);
		}
		for (float px : pole_x) poles(px, pole_y);
		for (float px : far_pole_x) poles(px, -pole_y);
		if (best >= 80.0f) return std::nullopt;
		return o + best * d;
	}
};

/** A 0.5 x 1 degree sweep from a sensor 1.8 m up at (x, y) facing +x or
 * -x (`reverse`), in that vehicle frame (origin on the road). */
std::vector<Eigen::Vector3f> sweep(const Street& street, float x, float y, bool reverse)
{
	std::vector<Eigen::Vector3f> pts;
	const Eigen::Vector3f sensor(x, y, 1.8f);
	const float heading = reverse ? float(M_PI) : 0.0f;
	for (int e = -24; e <= 4; e++)
		for (int a = 0; a < 720; a++)
		{
			const float az = float(a) * 0.5f * float(M_PI) / 180, el = float(e) * float(M_PI) / 180;
			const Eigen::Vector3f d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
			const auto hit = street.cast(sensor, d);
			if (!hit) continue;
			const Eigen::Vector3f local = *hit - Eigen::Vector3f(x, y, 0);
			pts.emplace_back(std::cos(heading) * local.x() + std::sin(heading) * local.y(),
							 -std::sin(heading) * local.x() + std::cos(heading) * local.y(), local.z());
		}
	return pts;
}

/** T_match_query of a query vehicle at (x, y), facing -x when `reverse`,
 * against a match vehicle at the origin facing +x. */
Eigen::Isometry3d placed(float x, float y, bool reverse)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = Eigen::AngleAxisd(reverse ? M_PI : 0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	T.translation() << x, y, 0;
	return T;
}

const Eigen::Vector3f kSensor(0, 0, 1.8f);
}  // namespace

TEST(FreeSpace, TheSameStreetAtTheTruePoseConflictsNowhereInEitherDirection)
{
	const Street street{{-14, -4, 7, 16}};
	const RayEnds match(sweep(street, 0, 0, false), kSensor);
	for (const bool reverse : {false, true})
	{
		const auto query = sweep(street, 5, -1.5f, reverse);
		const FreeSpaceConflicts c = freeSpaceConflicts(match, query, placed(5, -1.5f, reverse), 0.5, 1.0, 0.05);
		EXPECT_GT(c.checked, 3000u);
		EXPECT_LT(c.fraction(), 0.002) << (reverse ? "reverse" : "same direction") << ": " << c.conflicts;
	}
}

TEST(FreeSpace, ARepeatedStreetWithItsPolesElsewhereIsSeenThrough)
{
	const Street here{{-14, -4, 7, 16}}, elsewhere{{-9, 1, 12, 21}};
	const RayEnds match(sweep(here, 0, 0, false), kSensor);
	const auto query = sweep(elsewhere, 5, -1.5f, false);
	const FreeSpaceConflicts c = freeSpaceConflicts(match, query, placed(5, -1.5f, false), 0.5, 1.0, 0.05);
	// The facades agree; the poles, a few percent of the structure, stand
	// where the match's rays reached the facade behind them.
	EXPECT_GT(c.fraction(), 0.02) << c.conflicts << " of " << c.checked;
	const auto same = sweep(here, 5, -1.5f, false);
	EXPECT_GT(c.conflicts, 20 * (freeSpaceConflicts(match, same, placed(5, -1.5f, false), 0.5, 1.0, 0.05).conflicts + 1));
}

TEST(FreeSpace, SpaceTheMatchDidNotSeeIsNoConflict)
{
	// Behind the facade (occluded) and above the sweep's top beam.
	const Street street{{}};
	const RayEnds match(sweep(street, 0, 0, false), kSensor);
	const std::vector<Eigen::Vector3f> hidden{{0, 12, 2}, {10, -11, 3}, {3, 0, 30}};
	const FreeSpaceConflicts c = freeSpaceConflicts(match, hidden, Eigen::Isometry3d::Identity(), 0.5, 1.0, 0.05);
	EXPECT_EQ(c.conflicts, 0u);
	// In the street between the sensor and the facade: seen empty.
	const std::vector<Eigen::Vector3f> in_street{{0, 5, 2}, {-6, -4, 1}};
	EXPECT_EQ(freeSpaceConflicts(match, in_street, Eigen::Isometry3d::Identity(), 0.5, 1.0, 0.05).conflicts, 2u);
}

TEST(FreeSpace, AnEmptyScanChecksNothing)
{
	const RayEnds match({}, kSensor);
	const std::vector<Eigen::Vector3f> q{{1, 2, 3}};
	const FreeSpaceConflicts c = freeSpaceConflicts(match, q, Eigen::Isometry3d::Identity(), 0.5, 1.0, 0.05);
	EXPECT_EQ(c.checked, 0u);
	EXPECT_EQ(c.fraction(), 0.0);
}

// The refinement: the same street driven the other way is refined and
// accepted; a repeated street (the same facades, its trees and poles
// elsewhere) overlaps above the structure floor, and is refused because
// its poles stand where the match's rays reached the facades.
TEST(FreeSpace, TheRefinementRefusesARepeatedStreetAndAcceptsTheSameOneDrivenBack)
{
	// Trunks 0.6 m thick at irregular spacings: a street with its poles slid
	// along it no longer overlaps as well (bestSlideRival).
	const Street here{{-21, -16, -8, -5, 3, 7, 15, 20}, 6.0f, 0.3f, 30.0f},
		elsewhere{{-19, -12, -3, 0, 5, 11, 13, 23}, 6.0f, 0.3f, 30.0f};
	RegistrationScan match;
	match.points = sweep(here, 0, 0, false);
	match.sensor_origin = kSensor;
	VerificationOptions o;
	Eigen::Isometry3d start = placed(4.6f, -1.2f, true);
	start.linear() = start.linear() * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();

	// The query scan of `street` refined from the same start.
	auto refined = [&](const Street& street, VerificationResult& v) {
		v.accepted = true;
		v.T_match_query = toTPose(start);
		return refineWithScanRegistration(v, sweep(street, 5, -1.5f, true), match, o);
	};

	VerificationResult back;
	const ScanRefinementResult ok = refined(here, back);
	EXPECT_EQ(ok.check, ScanCheck::Refined) << back.reason;
	EXPECT_TRUE(back.accepted);
	EXPECT_LT(ok.seen_through.fraction(), 0.005) << back.reason;
	EXPECT_NEAR(back.T_match_query.x, 5.0, 0.05);

	VerificationResult repeated;
	const ScanRefinementResult no = refined(elsewhere, repeated);
	EXPECT_EQ(no.check, ScanCheck::NoOverlap) << repeated.reason;
	EXPECT_FALSE(repeated.accepted);
	// The facades overlap (0.88): structure overlap alone, even at the
	// earlier floor of 0.65, accepted this street.
	EXPECT_GT(no.structure_overlap, 0.65) << repeated.reason;
	EXPECT_GT(no.seen_through.fraction(), o.scan_max_seen_through) << repeated.reason;
	EXPECT_NE(repeated.reason.find("saw through"), std::string::npos) << repeated.reason;
}

// A street whose trees stand every 6 m: the pose slid one tree along
// overlaps as well, and the registration alone cannot tell them apart. A
// few poles on the far kerb can: slid 6 m, the query's poles stand where
// the match's rays reached the facade behind, so that pose is no rival and
// the same street driven back is accepted at the true pose.
TEST(FreeSpace, ASlidPoseThatSeesThroughTheMatchIsNoRival)
{
	std::vector<float> trees;
	for (float x = -30; x <= 30; x += 6) trees.push_back(x);
	const Street street{trees, 6.0f, 0.3f, 0.0f, {0.5f, 1.3f, 2.1f, 2.9f}};
	const auto match = sweep(street, 0, 0, false);
	const auto query = sweep(street, 5, -1.5f, true);
	const VerificationOptions o;
	ScanRegistrationParams params;
	params.structure_spacing_rad = o.scan_sample_spacing_deg * M_PI / 180;
	const PreparedScan prepared(match, params);
	const ScanRegistrationResult found = prepared.align(query, placed(5, -1.5f, true));
	ASSERT_TRUE(found.converged);

	const SlideRival blind = bestSlideRival(prepared, query, found, o);
	ASSERT_TRUE(blind.found);
	EXPECT_NEAR(blind.distance_m, 6.0, 0.3);
	EXPECT_GE(blind.structure_overlap, found.structure_overlap - o.scan_rival_margin)
		<< "without the free-space check the street is ambiguous along the road";

	const RayEnds rays(match, kSensor);
	const SlideRival seeing = bestSlideRival(prepared, query, found, o, &rays);
	if (seeing.found) EXPECT_LT(seeing.structure_overlap, found.structure_overlap - o.scan_rival_margin);

	RegistrationScan scan;
	scan.points = match;
	scan.sensor_origin = kSensor;
	VerificationResult v;
	v.accepted = true;
	v.T_match_query = toTPose(Eigen::Translation3d(0.4, 0.2, 0) * placed(5, -1.5f, true));
	const ScanRefinementResult r = refineWithScanRegistration(v, query, scan, o);
	EXPECT_EQ(r.check, ScanCheck::Refined) << v.reason;
	EXPECT_TRUE(v.accepted) << v.reason;
	EXPECT_NEAR(v.T_match_query.x, 5.0, 0.05);
	EXPECT_NEAR(v.T_match_query.y, -1.5, 0.05);
}

TEST(FreeSpace, ACarThatCameBetweenTheVisitsIsNoConflictButALongOrTallThingIs)
{
	// The same street; the query finds a car parked on its right kerb, and
	// another time a hedge 20 m long, where the match saw the road empty.
	const Street here{{-14, -4, 7, 16}};
	const RayEnds match(sweep(here, 0, 0, false), kSensor);
	MovableSize movable;
	movable.length_m = 6.0;
	movable.height_m = 2.2;
	Street with_car = here, with_hedge = here;
	with_car.blocks = {{12, -4.5f, 2.3f, 0.9f, 1.5f}};
	with_hedge.blocks = {{14, 4.5f, 10, 0.5f, 1.6f}};
	const Eigen::Isometry3d T = placed(5, -1.5f, false);

	const auto car = sweep(with_car, 5, -1.5f, false);
	const FreeSpaceConflicts all = freeSpaceConflicts(match, car, T, 0.5, 1.0, 0.05);
	const FreeSpaceConflicts sized = freeSpaceConflicts(match, car, T, 0.5, 1.0, 0.05, movable);
	EXPECT_GT(all.fraction(), 0.02) << all.conflicts << " of " << all.checked;
	EXPECT_LT(sized.fraction(), 0.002) << sized.conflicts << " of " << sized.checked;
	EXPECT_EQ(sized.conflicts + sized.movable, all.conflicts);
	EXPECT_NEAR(sized.fractionWithMovable(), all.fraction(), 1e-12);

	const auto hedge = sweep(with_hedge, 5, -1.5f, false);
	const FreeSpaceConflicts long_one = freeSpaceConflicts(match, hedge, T, 0.5, 1.0, 0.05, movable);
	EXPECT_GT(long_one.fraction(), 0.02) << long_one.conflicts << " of " << long_one.checked;
	EXPECT_LT(long_one.movable * 20, long_one.conflicts);  // a stray point or two beside it

	// The poles of a repeated street stand 5 m high: counted whatever
	// their footprint.
	const Street elsewhere{{-9, 1, 12, 21}};
	const FreeSpaceConflicts poles =
		freeSpaceConflicts(match, sweep(elsewhere, 5, -1.5f, false), T, 0.5, 1.0, 0.05, movable);
	EXPECT_GT(poles.fraction(), 0.02) << poles.conflicts << " of " << poles.checked;
}
