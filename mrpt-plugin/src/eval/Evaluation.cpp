/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/eval/Evaluation.h>
#include <placerec/pipeline/LoopDetector.h>
#include <placerec/pipeline/TrajectoryError.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace placerec
{
namespace
{
/** Ground-truth context shared by every column and curve. */
struct Truth
{
	const EvaluationOptions& o;
	const std::vector<std::optional<mrpt::math::TPose3D>>& poses;
	const Trajectory& trajectory;
	const RunFolder& run;
	std::vector<char> revisit;	///< per frame: a revisit is available

	double distance(size_t a, size_t b) const
	{
		const auto& p = *poses[a];
		const auto& q = *poses[b];
		return std::hypot(p.x - q.x, p.y - q.y, p.z - q.z);
	}
	bool known(size_t a, size_t b) const { return a < poses.size() && b < poses.size() && poses[a] && poses[b]; }
	bool truePlace(size_t a, size_t b) const { return known(a, b) && distance(a, b) <= o.true_distance_m; }

	JudgedLoop judge(size_t query, size_t match, double probability, const mrpt::math::TPose3D& T) const
	{
		JudgedLoop j;
		j.query_frame = query;
		j.match_frame = match;
		j.probability = probability;
		j.known = known(query, match);
		if (!j.known) return j;
		j.distance_m = distance(query, match);
		j.true_place = j.distance_m <= o.true_distance_m;
		const LoopTruth t = loopAgainstGroundTruth(
			trajectory, run.frames[query].timestamp_s, run.frames[match].timestamp_s, T);
		j.translation_error_m = t.translation_error_m;
		j.rotation_error_deg = t.rotation_error_deg;
		j.correct_transform = j.true_place && t.known && t.translation_error_m <= o.max_translation_error_m &&
							  t.rotation_error_deg <= o.max_rotation_error_deg;
		j.reverse = j.true_place && headingDifferenceDeg(query, match) > o.reverse_angle_deg;
		return j;
	}
	double headingDifferenceDeg(size_t a, size_t b) const
	{
		const mrpt::poses::CPose3D relative = mrpt::poses::CPose3D(*poses[a]) - mrpt::poses::CPose3D(*poses[b]);
		return std::abs(relative.yaw()) * 180 / M_PI;
	}
};

ColumnEvaluation countColumn(const std::string& name, std::vector<JudgedLoop> loops, const Truth& truth)
{
	ColumnEvaluation c;
	c.name = name;
	std::sort(loops.begin(), loops.end(),
			  [](const JudgedLoop& a, const JudgedLoop& b) { return a.query_frame < b.query_frame; });
	std::set<size_t> recalled;
	for (const auto& l : loops)
	{
		if (!l.known)
			c.unknown++;
		else if (l.true_place)
		{
			c.true_positives++;
			(l.correct_transform ? c.correct_transforms : c.wrong_transforms)++;
			if (l.reverse) c.reverse_true_positives++;
			if (truth.revisit[l.query_frame]) recalled.insert(l.query_frame);
		}
		else
			c.false_positives++;
	}
	c.revisit_queries = size_t(std::count(truth.revisit.begin(), truth.revisit.end(), 1));
	c.recalled_queries = recalled.size();
	c.loops = std::move(loops);
	return c;
}

/** The loops.csv rows of the streams, grouped by query frame. */
using RowsByQuery = std::map<size_t, std::vector<const RunLoop*>>;

/** The detector's fusion over one query frame's stream rows. */
std::optional<FusedLoop> fuse(
	const std::vector<const RunLoop*>& rows, const std::vector<std::string>& streams, const std::string& mode,
	const LoopDetectionOptions& fusion, double threshold)
{
	std::vector<StreamFrameResult> results;
	for (const auto& s : streams)
	{
		StreamFrameResult r;
		r.stream = s;
		r.has_sensor = true;
		for (const RunLoop* row : rows)
			if (row->stream == s && row->probability >= threshold)
			{
				StreamLoop l;
				l.query_frame = row->query_frame;
				l.match_frame = row->match_frame;
				l.probability = row->probability;
				l.verification.accepted = row->accepted;
				l.verification.T_match_query = row->T_match_query;
				l.verification.inliers = row->inliers;
				l.scan = row->scan_check;
				r.loop = l;
			}
		results.push_back(std::move(r));
	}
	LoopDetectionOptions o = fusion;
	o.fusion = mode;
	return fuseStreamLoops(results, o);
}

/** Loops accepted at `threshold`: a stream's own, or fused ("or", "and"). */
std::vector<JudgedLoop> acceptedLoops(
	const RowsByQuery& rows, const std::vector<std::string>& streams, const std::string& column,
	const LoopDetectionOptions& fusion, double threshold, const Truth& truth)
{
	std::vector<JudgedLoop> out;
	for (const auto& [query, list] : rows)
	{
		if (column == "OR" || column == "AND")
		{
			const auto f = fuse(list, streams, column == "OR" ? "or" : "and", fusion, threshold);
			if (f) out.push_back(truth.judge(f->query_frame, f->match_frame, f->probability, f->T_match_query));
			continue;
		}
		for (const RunLoop* row : list)
			if (row->stream == column && row->accepted && row->probability >= threshold)
				out.push_back(truth.judge(row->query_frame, row->match_frame, row->probability, row->T_match_query));
	}
	return out;
}

/** A point per distinct threshold, highest first, from (probability,
 * query frame, true place) positives. */
PrCurve curveOf(std::string name, std::vector<std::tuple<double, size_t, bool>> positives, const Truth& truth)
{
	PrCurve c;
	c.name = std::move(name);
	std::sort(positives.begin(), positives.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
	const size_t revisits = size_t(std::count(truth.revisit.begin(), truth.revisit.end(), 1));
	std::set<size_t> recalled;
	CurvePoint p;
	for (size_t i = 0; i < positives.size(); i++)
	{
		const auto& [probability, query, is_true] = positives[i];
		p.positives++;
		if (is_true)
		{
			p.true_positives++;
			if (truth.revisit[query]) recalled.insert(query);
		}
		if (i + 1 < positives.size() && std::get<0>(positives[i + 1]) == probability) continue;
		p.threshold = probability;
		p.recalled_queries = recalled.size();
		p.precision = double(p.true_positives) / double(p.positives);
		p.recall = revisits ? double(p.recalled_queries) / double(revisits) : 0;
		c.points.push_back(p);
	}
	return c;
}

/** Evaluation::breakdown of one stream. */
std::vector<RecallBreakdown> breakdownOf(
	const std::string& stream, const Evaluation& e, const RunFolder& run, const RowsByQuery& rows, const Truth& truth)
{
	// Per query frame: the stages its candidates and loops reached.
	struct Reached
	{
		bool best = false, top_k = false, tentative = false, accepted = false;
	};
	std::map<size_t, Reached> reached;
	const size_t k = size_t(e.options.breakdown_top_k);
	for (const auto& c : run.candidates)
		if (c.stream == stream && c.rank >= 1 && c.candidate_frame && truth.truePlace(c.frame, *c.candidate_frame))
		{
			if (c.rank == 1) reached[c.frame].best = true;
			if (c.rank <= k) reached[c.frame].top_k = true;
		}
	for (const auto& [query, list] : rows)
		for (const RunLoop* row : list)
			if (row->stream == stream && row->probability >= e.options.loop_threshold &&
				truth.truePlace(query, row->match_frame))
			{
				reached[query].tentative = true;
				if (row->accepted) reached[query].accepted = true;
			}
	std::vector<RecallBreakdown> out(2);
	out[0].direction = RevisitDirection::Same;
	out[1].direction = RevisitDirection::Reverse;
	for (auto& b : out) b.stream = stream;
	for (size_t i = 0; i < e.revisit_queries.size(); i++)
	{
		RecallBreakdown& b = out[e.revisit_directions[i] == RevisitDirection::Same ? 0 : 1];
		b.revisit_queries++;
		const auto it = reached.find(e.revisit_queries[i]);
		if (it == reached.end()) continue;
		b.best_candidate_true += it->second.best;
		b.top_k_true += it->second.top_k;
		b.tentative_true += it->second.tentative;
		b.accepted_true += it->second.accepted;
	}
	return out;
}
}  // namespace

const char* revisitDirectionName(RevisitDirection d)
{
	return d == RevisitDirection::Same ? "same direction" : "reverse";
}

double ColumnEvaluation::precision() const
{
	const size_t judged = true_positives + false_positives;
	return judged ? double(true_positives) / double(judged) : 1.0;
}

double ColumnEvaluation::recall() const
{
	return revisit_queries ? double(recalled_queries) / double(revisit_queries) : 0.0;
}

double PrCurve::recallAtFullPrecision() const
{
	double best = 0;
	for (const auto& p : points)
		if (p.true_positives == p.positives) best = std::max(best, p.recall);
	return best;
}

double PrCurve::maxF1() const
{
	double best = 0;
	for (const auto& p : points) best = std::max(best, p.f1());
	return best;
}

const ColumnEvaluation* Evaluation::column(const std::string& name) const
{
	for (const auto& c : columns)
		if (c.name == name) return &c;
	return nullptr;
}

std::vector<size_t> Evaluation::missedRevisits() const
{
	std::set<size_t> recalled;
	if (const auto* c = column("OR"))
		for (const auto& l : c->loops)
			if (l.true_place) recalled.insert(l.query_frame);
	std::vector<size_t> out;
	for (size_t q : revisit_queries)
		if (!recalled.count(q)) out.push_back(q);
	return out;
}

Evaluation evaluateRun(
	const RunFolder& run, const Trajectory& ground_truth, const EvaluationOptions& options,
	const LoopDetectionOptions& fusion)
{
	Evaluation e;
	e.options = options;
	for (const auto& f : run.frames) e.truth.push_back(ground_truth.interpolate(f.timestamp_s, 1.0));
	Truth truth{options, e.truth, ground_truth, run, std::vector<char>(run.frames.size(), 0)};

	// Revisits: an earlier frame, outside the exclusion window, in reach;
	// the nearest one tells the direction it was driven in.
	for (size_t q = 0; q < run.frames.size(); q++)
	{
		if (!e.truth[q]) continue;
		std::optional<size_t> nearest;
		for (size_t m = 0; m < q; m++)
			if (run.frames[q].timestamp_s - run.frames[m].timestamp_s >= options.exclusion_window_s &&
				truth.truePlace(q, m) && (!nearest || truth.distance(q, m) < truth.distance(q, *nearest)))
				nearest = m;
		if (!nearest) continue;
		truth.revisit[q] = 1;
		e.revisit_queries.push_back(q);
		e.revisit_directions.push_back(
			truth.headingDifferenceDeg(q, *nearest) > options.reverse_angle_deg ? RevisitDirection::Reverse
																				 : RevisitDirection::Same);
	}

	const std::vector<std::string> streams = run.streams();
	RowsByQuery stream_rows, fused_rows;
	for (const auto& l : run.loops) (l.stream == "fused" ? fused_rows : stream_rows)[l.query_frame].push_back(&l);
	const double threshold = options.loop_threshold;
	for (const auto& s : streams)
		e.columns.push_back(countColumn(s, acceptedLoops(stream_rows, streams, s, fusion, threshold, truth), truth));
	for (const char* fused : {"OR", "AND"})
		e.columns.push_back(
			countColumn(fused, acceptedLoops(stream_rows, streams, fused, fusion, threshold, truth), truth));
	std::vector<JudgedLoop> run_loops;
	for (const auto& [query, list] : fused_rows)
		for (const RunLoop* row : list)
			if (row->accepted && row->probability >= threshold)
				run_loops.push_back(truth.judge(row->query_frame, row->match_frame, row->probability, row->T_match_query));
	e.columns.push_back(countColumn("run", run_loops, truth));

	for (const auto& s : streams)
		for (auto& b : breakdownOf(s, e, run, stream_rows, truth)) e.breakdown.push_back(std::move(b));

	// Curves: FAB-MAP's best candidate alone, then with verification.
	for (const auto& s : streams)
	{
		std::vector<std::tuple<double, size_t, bool>> best;
		for (const auto& c : run.candidates)
			if (c.stream == s && c.rank == 1 && c.candidate_frame && c.frame < run.frames.size())
				best.emplace_back(c.probability, c.frame, truth.truePlace(c.frame, *c.candidate_frame));
		if (!best.empty()) e.curves.push_back(curveOf(s + ", FAB-MAP only", best, truth));
		std::vector<std::tuple<double, size_t, bool>> verified;
		for (const auto& [query, list] : stream_rows)
			for (const RunLoop* row : list)
				if (row->stream == s && row->accepted)
					verified.emplace_back(row->probability, query, truth.truePlace(query, row->match_frame));
		e.curves.push_back(curveOf(s + ", verified", verified, truth));
	}
	for (const char* fused : {"OR", "AND"})
	{
		// Each query's fused loop at the lowest threshold that admits it:
		// fusion is not monotone in the threshold (AND needs both streams),
		// so the fused loop is recomputed at each stream probability.
		std::vector<std::tuple<double, size_t, bool>> verified;
		for (const auto& [query, list] : stream_rows)
		{
			std::vector<double> levels;
			for (const RunLoop* row : list) levels.push_back(row->probability);
			std::sort(levels.begin(), levels.end(), std::greater<>());
			for (double level : levels)
				if (const auto f = fuse(list, streams, fused == std::string("OR") ? "or" : "and", fusion, level))
				{
					verified.emplace_back(level, query, truth.truePlace(query, f->match_frame));
					break;
				}
		}
		e.curves.push_back(curveOf(std::string(fused) + ", verified", verified, truth));
	}
	return e;
}

}  // namespace placerec
