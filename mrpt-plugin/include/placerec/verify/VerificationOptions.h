/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How a stereo loop's transform is found and verified. */
enum class StereoVerification
{
	Points,		 ///< 3D-3D: the two frames' triangulated points
	Projection,	 ///< 2D-3D: the match's points projected into the query's image
	Either		 ///< projection where it accepts, else the points
};

/** Geometric verification of a tentative loop (the paper's section III-B)
 * and the ground-vehicle gates that reject implausible transforms. */
struct VerificationOptions : public OptionsBase<VerificationOptions>
{
	static constexpr const char* kSection = "verification";

	/** Lowe's ratio test: a match is kept when its distance is below this
	 * fraction of the second-best one. */
	double ratio = 0.9;
	/** Matches must also be mutual best matches. */
	bool mutual = true;
	int ransac_iterations = 2000;
	/** A match supports a hypothesis when its point lands this close. */
	double inlier_threshold_m = 0.5;
	/** Fewer inliers: no loop. */
	int min_inliers = 12;
	/** The lidar stream's loops need this many. Few: a lidar loop is decided
	 * by the scan registration its feature transform seeds (the whole scan's
	 * overlap, structure above the road and degeneracy, see below), which
	 * tells a repeated street from the same street where 15 inliers did not
	 * (salient points of fences, poles and kerbs repeat along a road: loops
	 * 12 m off the truth reached 13 and 14). Measured on tuning worlds: true
	 * revisits a few metres off the earlier pose often give 6 - 14 inliers.
	 * Without scan refinement the features decide alone, and need
	 * `min_inliers_lidar_unrefined`. */
	int min_inliers_lidar = 6;
	int min_inliers_lidar_unrefined = 15;
	/** ... nor when the inliers are under this fraction of the matches;
	 * the lidar stream, whose scans decide, `min_inlier_ratio_lidar`: a
	 * sweep described with its local map has more salient points, so more
	 * putative matches for the same inliers (tuning worlds, 0.1 -> 0.05:
	 * lidar loops +7 to +41%, no false loop). */
	double min_inlier_ratio = 0.1;
	double min_inlier_ratio_lidar = 0.05;
	/** Gates: a ground vehicle revisiting a place is near the earlier pose
	 * and level with it. "Near" is the place radius the evaluation judges
	 * loops by ([evaluation] true_distance_m): a view of the same street
	 * from 13 m back can be matched with a perfect transform, but it is not
	 * the place the vehicle was at. */
	double max_translation_m = 8.0;
	double max_roll_deg = 10.0, max_pitch_deg = 10.0;
	/** Ambiguity: rejected when a rival hypothesis (farther than these from
	 * the best one) has this fraction of the best one's RANSAC support. */
	double max_rival_ratio = 0.6;
	double rival_distance_m = 2.0;
	double rival_angle_deg = 10.0;
	/** Points with covariances (stereo): rejected when the transform is
	 * this uncertain (one sigma) along its least determined translation or
	 * rotation direction: far features along similar rays fit many
	 * transforms, and an inlier count does not show it. */
	double max_translation_sigma_m = 1e6;
	double max_rotation_sigma_deg = 180.0;
	/** Stereo loops: how they are verified, and for the 2D-3D verification
	 * the reprojection error (pixels) within which a match supports a pose
	 * (the match's depth error moves its projection too: a point 40 m away
	 * known to 5 m, seen from 2 m aside, lands about 3 px off). */
	StereoVerification stereo_verification = StereoVerification::Projection;
	double reprojection_threshold_px = 3.0;
	/** A stereo loop accepted by projection is verified the other way too
	 * (the query's points projected into the match's image), and rejected
	 * unless that is accepted within these of the first pose: each way
	 * rests on one frame's stereo depths, and one frame's can be wrong
	 * throughout (a rural frame's points put its loop at twice the true
	 * 1.8 m; the other way was 5 mm off). 0 m: one way only. */
	double two_way_tolerance_m = 0.5;
	/** A depth error scales a way's translation, but its rotation rests on
	 * the bearings: two ways a degree or more apart (2D-3D rotation sigmas
	 * are 0.1 - 0.5 degrees) mean one of them is wrong. 2 degrees kept a
	 * rural loop of like bushes a metre from the camera whose ways were
	 * 1.8 degrees apart and both 6.8 degrees off. */
	double two_way_tolerance_deg = 1.0;
	/** Beyond that tolerance and up to these, the loop keeps the pose
	 * half way between the two ways, its information widened by the gap
	 * (src/verify/TwoWayAgreement.h): neither way is then the better
	 * guess, and the pose half way is within half the gap of the better
	 * one. The
	 * caps stay under the 1 m / 5 degrees a loop's transform is judged by.
	 * At or under the tolerance: the tolerance alone. */
	double two_way_max_m = 1.0;
	double two_way_max_deg = 1.0;
	/** A stereo loop verified by projection that found a pose with at
	 * least `guided_min_inliers` inliers but fewer than `min_inliers` is
	 * verified again with the matches guided matching finds at that pose
	 * added, when they are at least `min_inliers`
	 * (src/verify/MatchesAtPose.h): a query keypoint, triangulated or
	 * image-only, within
	 * `guided_window_px` of where the pose projects a match point (widened
	 * by the point's covariance), nearer in descriptor space than
	 * `guided_ratio` times the window's second nearest and within
	 * `guided_max_distance` of the descriptors' mean length. Every gate
	 * then applies to the larger set as to the first. 0: off. */
	int guided_min_inliers = 6;
	double guided_window_px = 4.0;
	double guided_ratio = 0.9;
	double guided_max_distance = 0.5;
	/** A stereo loop accepted by projection is rejected unless moving the
	 * query camera this far along any axis, with the rotation and every
	 * inlier's depth (within its stereo prior) re-fitted, raises the
	 * reprojection cost by at least `translation_profile_chi2`
	 * (profileTranslation in src/verify/TranslationProfile.h): the
	 * linearised information cannot see that far points' depth errors absorb
	 * a sideways shift and a yaw together. The default is the place
	 * accuracy a loop is judged by (1 m); chi-square 10.83: 99.9% with one
	 * degree of freedom. 0 m: off. */
	double translation_profile_m = 1.0;
	double translation_profile_chi2 = 10.83;
	/** A stereo loop accepted by projection is rejected when its pose slid
	 * along the road (every quarter metre from `rival_distance_m` to this, each
	 * way) finds, by guided matching, at least `1 - image_rival_margin` as
	 * many matches as the pose among the points the slide moves in the
	 * image (strongestSlideRival, src/verify/SlideRival.h): a row of like
	 * bushes or posts lets the features pair with the next ones along; and
	 * when fewer than `image_rival_min_matches` of the pose's matches are
	 * among those points (nothing places the query along the road to
	 * metres). 0 m: off. */
	double image_rival_search_m = 6.0;
	double image_rival_margin = 0.2;
	int image_rival_min_matches = 4;
	/** Seed of RANSAC's sampling (results are reproducible). */
	int seed = 1;
	/** Where both frames have a lidar scan, an accepted loop's transform is
	 * refined by point-to-plane ICP of the two scans (thinned to voxels of
	 * this size); the loop is rejected when the scans overlap less than
	 * this fraction after it, or when ICP moves the transform further than
	 * the two corrections below (the features and the scans disagree). */
	bool scan_refinement = true;
	double scan_voxel_m = 0.3;
	/** Register each frame's local map (the sweep and its neighbours,
	 * LidarReadingOptions::local_map_*) rather than its sweep alone: far
	 * structure and leaves that one sweep samples sparsely are sampled by
	 * three, so true rural places overlap as true places do (held-out and
	 * tuning worlds: rural lidar loops up by 0 - 40%, urban unchanged, no
	 * false loop). */
	bool scan_local_map = true;
	double scan_min_overlap = 0.5;
	/** ... or when the structure above the road (query points 0.5 m up:
	 * walls, poles, trees) overlaps less than this: every road overlaps
	 * every other, and a symmetric junction or a repeated street matched
	 * the wrong way round still overlaps 0.5 - 0.8 road included (measured
	 * on simulated drives: false loops' structure 0.31 - 0.50, true loops'
	 * 0.81 - 0.98; but true rural places driven the other way, among trees,
	 * 0.45 - 0.64), ... */
	double scan_min_structure_overlap = 0.40;
	/** ... or when more than this fraction of the query's structure points
	 * lies where the match's rays went through (freeSpaceConflicts): a
	 * lidar sees the space before its returns empty, so the same place
	 * aligned leaves the other scan's trees and walls where its rays end,
	 * and a repeated street puts them in the open. Tuning worlds (urban
	 * 301, 302, rural 401 - 404): true places 0.000 - 0.006 (0.000 - 0.001
	 * at structure overlaps 0.45 - 0.64), false ones 0.057 - 0.31. */
	double scan_max_seen_through = 0.02;
	/** ... not counting conflicts in clusters no longer across than
	 * scan_movable_length_m and no higher above the query's road than
	 * scan_movable_height_m: the size of a car or a person (MovableSize).
	 * Between two visits parked cars come and go and traffic and people
	 * pass; a car that was not there before stands where the first visit's
	 * rays reached the kerb. Physical sizes, not fitted to drives (cars of
	 * 3.9 - 4.9 m, people up to 1.95 m; 0: every conflict counts). */
	double scan_movable_length_m = 6.0;
	double scan_movable_height_m = 2.2;
	/** The lidar's sample spacing (degrees): a structure point overlaps
	 * when a match point lies within 0.4 m or 1.5 spacings at its range,
	 * as two scans sample a far tree or wall at different spots (0: 0.4 m
	 * at every range). An HDL-64E's rings are 0.4 degrees apart. */
	double scan_sample_spacing_deg = 0.5;
	/** ... or when ICP moves the features' transform further than this
	 * (the scans disagree with the features) ... */
	double scan_max_correction_m = 2.0;
	double scan_max_correction_deg = 5.0;
	/** ... where the translation limit holds unless the features'
	 * translation is within this of zero (0: never): matches of the
	 * sensor's own sampling pattern. On a uniform
	 * hedge or verge the rings fall at the same sensor-relative spots of
	 * any stretch, and VD-LSD keypoints there match at zero offset (rural
	 * 214's rejected revisits one frame spacing apart: features 0.15 -
	 * 0.40 m, truth and ICP 2.6 - 3.1 m); such features say nothing of the
	 * position, so the scans' own checks decide. The rotation limit still
	 * holds. */
	double scan_sensor_bound_m = 0.5;
	/** ... or when the registration is degenerate: its weakest translation
	 * direction's constraint (ScanRefinementResult::weakest_constraint, the
	 * mean squared normal component along it) is under this. */
	double scan_min_constraint = 0.005;
	/** ... or when it is ambiguous along the road (bestSlideRival): ICP
	 * restarted from the found pose slid every 2 m up to this far each way
	 * along the road converges more than rival_distance_m away to a pose
	 * whose structure overlaps within scan_rival_margin of the found
	 * pose's (0: off). */
	double scan_rival_search_m = 6.0;
	double scan_rival_margin = 0.1;

	/** These options as the stream uses them (its own min_inliers). */
	VerificationOptions forStream(const std::string& stream) const
	{
		VerificationOptions o = *this;
		if (stream == "lidar" && scan_refinement)
		{
			o.min_inliers = min_inliers_lidar;
			o.min_inlier_ratio = min_inlier_ratio_lidar;
		}
		else if (stream == "lidar")
			o.min_inliers = min_inliers_lidar_unrefined;
		return o;
	}

	template <class V>
	void visitFields(V& v)
	{
		v.real("ratio", ratio, 0.1, 1.0, "best / second-best distance");
		v.flag("mutual", mutual, "keep mutual best matches only");
		v.integer("ransac_iterations", ransac_iterations, 1, 10000000, "hypotheses");
		v.real("inlier_threshold_m", inlier_threshold_m, 0.001, 100.0, "metres");
		v.integer("min_inliers", min_inliers, 3, 1000000, "matches");
		v.integer("min_inliers_lidar", min_inliers_lidar, 3, 1000000, "matches, lidar stream, scans decide");
		v.integer("min_inliers_lidar_unrefined", min_inliers_lidar_unrefined, 3, 1000000,
				  "matches, lidar stream, no scan refinement");
		v.real("min_inlier_ratio", min_inlier_ratio, 0.0, 1.0, "of the matches");
		v.real("min_inlier_ratio_lidar", min_inlier_ratio_lidar, 0.0, 1.0, "of the matches, lidar stream, scans decide");
		v.real("max_translation_m", max_translation_m, 0.0, 1000.0, "metres");
		v.real("max_roll_deg", max_roll_deg, 0.0, 180.0, "degrees");
		v.real("max_pitch_deg", max_pitch_deg, 0.0, 90.0, "degrees");
		v.real("max_rival_ratio", max_rival_ratio, 0.0, 10.0, "of the best support; above 1: off");
		v.real("rival_distance_m", rival_distance_m, 0.0, 1000.0, "metres");
		v.real("rival_angle_deg", rival_angle_deg, 0.0, 180.0, "degrees");
		v.real("max_translation_sigma_m", max_translation_sigma_m, 0.0, 1e6, "metres, one sigma");
		v.real("max_rotation_sigma_deg", max_rotation_sigma_deg, 0.0, 180.0, "degrees, one sigma");
		v.enumeration("stereo_verification", stereo_verification,
				 {{"points", StereoVerification::Points}, {"projection", StereoVerification::Projection},
				  {"either", StereoVerification::Either}},
				 "stereo loops' geometry");
		v.real("reprojection_threshold_px", reprojection_threshold_px, 0.1, 100.0, "pixels");
		v.real("two_way_tolerance_m", two_way_tolerance_m, 0.0, 100.0, "metres, 0: off");
		v.real("two_way_tolerance_deg", two_way_tolerance_deg, 0.0, 180.0, "degrees");
		v.real("two_way_max_m", two_way_max_m, 0.0, 100.0, "metres");
		v.real("two_way_max_deg", two_way_max_deg, 0.0, 180.0, "degrees");
		v.integer("guided_min_inliers", guided_min_inliers, 0, 1000000, "inliers of the first pose, 0: off");
		v.real("guided_window_px", guided_window_px, 0.1, 100.0, "pixels");
		v.real("guided_ratio", guided_ratio, 0.1, 1.0, "best / second-best distance in the window");
		v.real("guided_max_distance", guided_max_distance, 0.0, 2.0, "of the descriptors' mean length");
		v.real("translation_profile_m", translation_profile_m, 0.0, 100.0, "metres, 0: off");
		v.real("translation_profile_chi2", translation_profile_chi2, 0.0, 1e6, "chi-square, one dof");
		v.integer("seed", seed, 0, 2147483647, "RANSAC sampling seed");
		v.flag("scan_refinement", scan_refinement, "refine accepted loops by ICP of the scans");
		v.real("scan_voxel_m", scan_voxel_m, 0.05, 5.0, "metres");
		v.flag("scan_local_map", scan_local_map, "register the sweeps' local maps, not the sweeps alone");
		v.real("scan_min_overlap", scan_min_overlap, 0.0, 1.0, "fraction of the query scan");
		v.real("scan_min_structure_overlap", scan_min_structure_overlap, 0.0, 1.0, "fraction of the structure points");
		v.real("scan_max_seen_through", scan_max_seen_through, 0.0, 1.0, "fraction of the structure points");
		v.real("scan_movable_length_m", scan_movable_length_m, 0.0, 100.0, "metres, 0: every conflict counts");
		v.real("scan_movable_height_m", scan_movable_height_m, 0.0, 100.0, "metres above the road");
		v.real("scan_sample_spacing_deg", scan_sample_spacing_deg, 0.0, 10.0, "degrees, 0: a fixed distance");
		v.real("scan_max_correction_m", scan_max_correction_m, 0.0, 100.0, "metres");
		v.real("scan_max_correction_deg", scan_max_correction_deg, 0.0, 180.0, "degrees");
		v.real("scan_sensor_bound_m", scan_sensor_bound_m, 0.0, 100.0, "metres, 0: off");
		v.real("scan_min_constraint", scan_min_constraint, 0.0, 1.0, "mean squared normal component");
		v.real("image_rival_search_m", image_rival_search_m, 0.0, 100.0, "metres each way, 0: off");
		v.real("image_rival_margin", image_rival_margin, -1.0, 1.0, "share of the pose's guided matches");
		v.integer("image_rival_min_matches", image_rival_min_matches, 0, 1000000, "guided matches");
		v.real("scan_rival_search_m", scan_rival_search_m, 0.0, 100.0, "metres each way, 0: off");
		v.real("scan_rival_margin", scan_rival_margin, -1.0, 1.0, "structure overlap");
	}
};

}  // namespace placerec
