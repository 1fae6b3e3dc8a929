/* Multi-sensor place recognition (placerec). */
#include "LoopTables.h"

#include <mrpt/core/format.h>
#include <placerec/eval/RunFolder.h>
#include <placerec/io/AtomicFile.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace placerec
{
namespace
{
/** A reason never breaks the CSV: commas become semicolons. */
std::string csvText(std::string s)
{
	for (auto& c : s)
		if (c == ',' || c == '\n' || c == '"') c = ';';
	return s;
}

void openOrThrow(std::ofstream& out, const std::string& path)
{
	out.open(path);
	if (!out) throw std::runtime_error(path + ": cannot open for writing");
}

void renameOrThrow(const std::string& from, const std::string& to)
{
	std::error_code ec;
	std::filesystem::rename(from, to, ec);
	if (ec) throw std::runtime_error(to + ": cannot rename " + from + " onto it (" + ec.message() + ")");
}
}  // namespace

const char* placeUpdateName(PlaceUpdate u)
{
	switch (u)
	{
		case PlaceUpdate::AddedNewPlace: return "added";
		case PlaceUpdate::MergedIntoPlace: return "merged";
		case PlaceUpdate::SkippedAsRepeat: return "repeat";
	}
	return "?";
}

LoopsCsv::LoopsCsv(const std::string& path) : m_partial(path + ".partial")
{
	openOrThrow(m_out, m_partial);
	m_out << kLoopsCsvHeader << "\n" << std::flush;
}

LoopsCsv::~LoopsCsv()
{
	if (m_committed || m_rows > 0) return;
	m_out.close();
	std::error_code ec;
	std::filesystem::remove(m_partial, ec);
}

void LoopsCsv::row(
	size_t query, size_t match, const std::vector<double>& times, const std::string& stream, double probability,
	size_t inliers, bool accepted, const std::string& reason, const mrpt::math::TPose3D& p, size_t hypotheses,
	size_t rank, ScanCheck scan)
{
	const double deg = 180 / M_PI;
	m_rows++;
	m_out << mrpt::format(
		"%zu,%zu,%.6f,%.6f,%s,%.9g,%zu,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu,%zu,%s\n", query, match, times.at(query),
		times.at(match), stream.c_str(), probability, inliers, accepted ? 1 : 0, csvText(reason).c_str(), p.x, p.y,
		p.z, p.roll * deg, p.pitch * deg, p.yaw * deg, hypotheses, rank, scanCheckName(scan));
}

void LoopsCsv::add(const FrameResult& f, const std::vector<double>& times)
{
	bool any = false;
	for (const auto& s : f.streams)
		if (s.loop)
		{
			const auto& v = s.loop->verification;
			row(s.loop->query_frame, s.loop->match_frame, times, s.stream, s.loop->probability, v.inliers,
				v.accepted, v.reason, v.T_match_query, s.loop->hypotheses.size(), s.loop->rank, s.loop->scan);
			any = true;
		}
	if (f.fused)
	{
		const auto& l = *f.fused;
		row(l.query_frame, l.match_frame, times, "fused", l.probability, l.inliers, true, "accepted (" + l.streams + ")",
			l.T_match_query, 0, 0, l.scan);
		any = true;
	}
	if (any) m_out.flush();
	if (!m_out) throwWriteFailed(m_partial);
}

void LoopsCsv::commit(const std::string& final_path)
{
	m_out.close();
	if (!m_out) throwWriteFailed(m_partial);
	renameOrThrow(m_partial, final_path);
	m_committed = true;
}

CandidatesCsv::CandidatesCsv(std::string path) : m_path(std::move(path)), m_tmp(m_path + ".tmp")
{
	openOrThrow(m_out, m_tmp);
	m_out << kCandidatesHeader;
}

CandidatesCsv::~CandidatesCsv()
{
	if (m_committed) return;
	m_out.close();
	std::error_code ec;
	std::filesystem::remove(m_tmp, ec);
}

void CandidatesCsv::add(const FrameResult& f)
{
	for (const auto& s : f.streams)
		if (s.has_sensor)
			writeCandidateRows(
				m_out, s.stream, f.frame, f.timestamp_s, s.step, s.candidate_frames, s.loop ? s.loop->fabmap_hypotheses : 0);
	if (!m_out) throwWriteFailed(m_tmp);
}

const char* const kCandidatesHeader =
	"stream,frame,timestamp_s,update,place,new_place_probability,rank,candidate_place,candidate_frame,"
	"probability,log_likelihood,tentative_loop\n";

void writeCandidateRows(
	std::ostream& out, const std::string& stream, size_t frame, double timestamp_s, const FabMapStep& step,
	const std::vector<size_t>& candidate_frames, size_t hypotheses)
{
	const auto& q = step.query;
	const std::string head = mrpt::format(
		"%s,%zu,%.6f,%s,%u,%.9g,", stream.c_str(), frame, timestamp_s, placeUpdateName(step.update), step.place,
		q.new_place_probability);
	if (q.candidates.empty()) out << head << "0,,,,,0\n";
	for (size_t k = 0; k < q.candidates.size(); k++)
	{
		const auto& c = q.candidates[k];
		out << head
			<< mrpt::format(
				   "%zu,%u,%zu,%.9g,%.6f,%d\n", k + 1, c.place, candidate_frames.at(k), c.probability,
				   c.log_likelihood, k < hypotheses ? 1 : 0);
	}
}

void CandidatesCsv::commit()
{
	m_out.close();
	if (!m_out) throwWriteFailed(m_tmp);
	renameOrThrow(m_tmp, m_path);
	m_committed = true;
}

}  // namespace placerec
