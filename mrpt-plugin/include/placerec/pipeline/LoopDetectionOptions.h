/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/fabmap/LoopHypothesisRule.h>

#include <algorithm>
#include <string>

namespace placerec
{
/** How the two streams' verified loops become the loops handed to SLAM
 * (the paper's section III-C). */
struct LoopDetectionOptions : public OptionsBase<LoopDetectionOptions>
{
	static constexpr const char* kSection = "loop_detection";

	/** or: a loop when either stream verifies one (where both do, the more
	 * probable one's transform); and: only when both verify a loop to the
	 * same place; video / lidar: that stream alone. */
	std::string fusion = "or";
	/** AND: the two streams' match frames are one place when the verified
	 * transforms put them at most this far apart (the query seen from
	 * each match: T_lidar_match_query * T_video_match_query^-1). No pose
	 * prior is needed, and two loops to places a street apart never fuse. */
	double and_max_distance_m = 3.0;
	/** OR and AND leave out a video loop whose scans were registered and
	 * contradict it (ScanCheck::NoOverlap or Disagrees): the fused decision
	 * uses both sensors, the video stream's own uses its features alone. */
	bool fused_scan_check = true;
	/** Run the two streams' features of a frame on two threads. */
	bool parallel_streams = true;
	/** Multi-hypothesis verification (LoopHypothesisRule): each stream
	 * verifies up to this many of FAB-MAP's best candidates ... */
	int max_hypotheses = 15;
	/** ... the video stream up to this many instead (0: max_hypotheses).
	 * Its own cap because the streams differ in where a revisit's true
	 * place ranks and in what a hypothesis costs: FAB-MAP's best video
	 * candidate is usually the place, while a reverse lidar revisit's true
	 * place is often far down the list, and a 2D-3D video verification
	 * costs several lidar ones. */
	int video_max_hypotheses = 5;
	/** ... whose posterior reaches this; the query is a tentative loop when
	 * they reach [fabmap] loop_probability_threshold together, and the
	 * verified hypothesis with the most inliers is the loop. 0 (with the
	 * threshold 0): the best candidates of every frame, however the
	 * posterior is spread; FAB-MAP ranks, verification decides. */
	double hypothesis_floor = 0.0;
	/** Neighbour hypotheses: when none of the video stream's hypotheses
	 * verifies, it verifies also the places up to this many either side of
	 * FAB-MAP's best candidate (in the order the places were added: the
	 * frames before and after it), those not verified already and old
	 * enough to be candidates. A revisit's posterior is often split between
	 * neighbouring frames, and the most probable is not always the one
	 * nearest the query: a few metres more cost a rural view most of the
	 * features it shares. The lidar stream verifies its 15 best
	 * candidates, which mostly hold the neighbours already: its own count
	 * (0: none). */
	int video_neighbour_hypotheses = 1;
	int neighbour_hypotheses = 0;
	/** Odometry gate, off by default (the verifier decides): where both
	 * frames have an odometry pose, a loop is rejected when its transform
	 * and the odometry's relative pose differ by more than odometry_gate_m
	 * plus odometry_gate_per_m of the distance driven between the two
	 * frames. 0 and 0: off. */
	double odometry_gate_m = 0.0;
	double odometry_gate_per_m = 0.0;
	/** ... or whose rotation differs from the odometry's by more than this.
	 * 180: off. */
	double odometry_gate_deg = 180.0;

	/** The most hypotheses `stream` ("video" or "lidar") verifies a frame. */
	int maxHypotheses(const std::string& stream) const
	{
		return stream == "video" && video_max_hypotheses > 0 ? video_max_hypotheses : max_hypotheses;
	}

	/** The neighbour hypotheses `stream` adds on each side. */
	int neighbourHypotheses(const std::string& stream) const
	{
		return stream == "video" ? video_neighbour_hypotheses : neighbour_hypotheses;
	}

	/** `fabmap` reporting at least `stream`'s hypotheses a query: they are
	 * drawn from FAB-MAP's reported candidates, so a top_candidates under
	 * the cap would cap them silently. */
	FabMapOptions reportingHypotheses(FabMapOptions fabmap, const std::string& stream) const
	{
		fabmap.top_candidates = std::max(fabmap.top_candidates, maxHypotheses(stream));
		return fabmap;
	}

	/** The rule that picks `stream`'s hypotheses (FabMap.h). */
	LoopHypothesisRule hypothesisRule(double loop_probability_threshold, const std::string& stream) const
	{
		return {loop_probability_threshold, hypothesis_floor, size_t(maxHypotheses(stream))};
	}

	template <class V>
	void visitFields(V& v)
	{
		v.choice("fusion", fusion, {"or", "and", "video", "lidar"}, "how streams combine");
		v.real("and_max_distance_m", and_max_distance_m, 0.0, 1000.0, "metres between the match frames");
		v.flag("fused_scan_check", fused_scan_check, "fusion leaves out video loops the scans contradict");
		v.flag("parallel_streams", parallel_streams, "one thread per stream");
		v.integer("max_hypotheses", max_hypotheses, 1, 100, "candidates verified per stream and frame");
		v.integer("video_max_hypotheses", video_max_hypotheses, 0, 100, "the video stream's (0: max_hypotheses)");
		v.real("hypothesis_floor", hypothesis_floor, 0.0, 1.0, "FAB-MAP posterior");
		v.integer("video_neighbour_hypotheses", video_neighbour_hypotheses, 0, 10, "places each side of the best");
		v.integer("neighbour_hypotheses", neighbour_hypotheses, 0, 10, "the lidar stream's");
		v.real("odometry_gate_m", odometry_gate_m, 0.0, 1e6, "metres");
		v.real("odometry_gate_per_m", odometry_gate_per_m, 0.0, 10.0, "of the distance driven");
		v.real("odometry_gate_deg", odometry_gate_deg, 0.0, 180.0, "degrees");
	}
};

}  // namespace placerec
