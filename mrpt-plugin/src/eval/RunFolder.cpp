/* Multi-sensor place recognition (placerec). */
#include <placerec/eval/RunFolder.h>
#include <placerec/io/InputError.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

namespace placerec
{
namespace
{
namespace fs = std::filesystem;

/** Reads a CSV file with an exact header; calls `row` with each line's
 * fields and a parser that names the file and line on error. */
class CsvReader
{
   public:
	CsvReader(std::string path, const std::string& header) : m_path(std::move(path))
	{
		m_in.open(m_path);
		if (!m_in) throw InputError(m_path, "cannot be opened");
		std::string first;
		if (!std::getline(m_in, first)) throw InputError(m_path, "is empty (expected the header '" + header + "')");
		if (first != header) throw InputError(m_path, "line 1: expected the header '" + header + "', found '" + first + "'");
		m_columns = size_t(std::count(header.begin(), header.end(), ',')) + 1;
	}

	/** False at the end of the file. */
	bool next()
	{
		std::string line;
		while (std::getline(m_in, line))
		{
			m_line++;
			if (line.empty()) continue;
			m_fields.clear();
			std::stringstream ss(line);
			std::string f;
			while (std::getline(ss, f, ',')) m_fields.push_back(f);
			if (!line.empty() && line.back() == ',') m_fields.emplace_back();
			if (m_fields.size() != m_columns)
				fail("has " + std::to_string(m_fields.size()) + " fields, expected " + std::to_string(m_columns) +
					 " (a truncated file?)");
			return true;
		}
		return false;
	}

	const std::string& text(size_t i) const { return m_fields.at(i); }
	double real(size_t i) const
	{
		const std::string& s = m_fields.at(i);
		char* end = nullptr;
		errno = 0;
		const double v = std::strtod(s.c_str(), &end);
		if (s.empty() || *end || errno) fail("field " + std::to_string(i + 1) + " '" + s + "' is not a number");
		return v;
	}
	size_t index(size_t i) const
	{
		const std::string& s = m_fields.at(i);
		char* end = nullptr;
		errno = 0;
		const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
		if (s.empty() || *end || errno || s[0] == '-')
			fail("field " + std::to_string(i + 1) + " '" + s + "' is not a non-negative integer");
		return size_t(v);
	}
	[[noreturn]] void fail(const std::string& what) const
	{
		throw InputError(m_path, "line " + std::to_string(m_line) + ": " + what);
	}

   private:
	std::string m_path;
	std::ifstream m_in;
	size_t m_columns = 0, m_line = 1;
	std::vector<std::string> m_fields;
};

/** A string field of report.json (the writer's escapes undone). */
std::string reportString(const std::string& json, const std::string& key)
{
	const std::regex re("\"" + key + "\"\\s*:\\s*\"((?:[^\"\\\\]|\\\\.)*)\"");
	std::smatch m;
	if (!std::regex_search(json, m, re)) return {};
	std::string out;
	const std::string s = m[1];
	for (size_t i = 0; i < s.size(); i++)
	{
		if (s[i] == '\\' && i + 1 < s.size())
		{
			const char c = s[++i];
			out += c == 'n' ? '\n' : c == 't' ? '\t' : c;
		}
		else
			out += s[i];
	}
	return out;
}
}  // namespace

const char* const kLoopsCsvHeader =
	"query_frame,match_frame,query_time,match_time,stream,probability,inliers,accepted,reason,x,y,z,roll_deg,pitch_deg,yaw_deg,hypotheses,hypothesis_rank,scan_check";

std::vector<std::string> RunFolder::streams() const
{
	std::vector<std::string> out;
	auto add = [&](const std::string& s) {
		if (s != "fused" && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
	};
	for (const auto& c : candidates) add(c.stream);
	for (const auto& l : loops) add(l.stream);
	return out;
}

RunFolder readRunFolder(const std::string& dir)
{
	RunFolder run;
	run.dir = dir;
	if (!fs::is_directory(dir)) throw InputError(dir, "is not a folder");
	if (!fs::exists(fs::path(dir) / "frames.csv"))
		throw InputError(dir, "is not an output folder of placerec-detect (it has no frames.csv)");

	{
		CsvReader csv((fs::path(dir) / "frames.csv").string(),
					  "frame,timestamp_s,lidar_points,lidar_model,stereo_image,odom_x,odom_y,odom_z,gt_x,gt_y,gt_z");
		while (csv.next())
		{
			RunFrame f;
			f.frame = csv.index(0);
			f.timestamp_s = csv.real(1);
			if (f.frame != run.frames.size())
				csv.fail("frame " + std::to_string(f.frame) + " where frame " + std::to_string(run.frames.size()) +
						 " was expected");
			run.frames.push_back(f);
		}
	}
	const fs::path loops = fs::path(dir) / "loops.csv";
	if (!fs::exists(loops))
		throw InputError(loops.string(), fs::exists(loops.string() + ".partial")
											 ? "missing: the run was interrupted (loops.csv.partial holds what it found)"
											 : "missing (a run without a model has no loops)");
	{
		CsvReader csv(loops.string(), kLoopsCsvHeader);
		while (csv.next())
		{
			RunLoop l;
			l.query_frame = csv.index(0);
			l.match_frame = csv.index(1);
			l.query_time_s = csv.real(2);
			l.match_time_s = csv.real(3);
			l.stream = csv.text(4);
			l.probability = csv.real(5);
			l.inliers = csv.index(6);
			l.accepted = csv.index(7) != 0;
			l.reason = csv.text(8);
			const double d = M_PI / 180;
			l.T_match_query = mrpt::math::TPose3D(
				csv.real(9), csv.real(10), csv.real(11), csv.real(14) * d, csv.real(13) * d, csv.real(12) * d);
			l.hypotheses = csv.index(15);
			l.hypothesis_rank = csv.index(16);
			const auto check = parseScanCheck(csv.text(17));
			if (!check) csv.fail("field 18 '" + csv.text(17) + "' is not a scan check");
			l.scan_check = *check;
			if (l.query_frame >= run.frames.size() || l.match_frame >= run.frames.size())
				csv.fail("frame " + std::to_string(std::max(l.query_frame, l.match_frame)) + " is not in frames.csv");
			run.loops.push_back(l);
		}
	}
	const fs::path candidates = fs::path(dir) / "candidates.csv";
	if (fs::exists(candidates))
	{
		CsvReader csv(candidates.string(),
					  "stream,frame,timestamp_s,update,place,new_place_probability,rank,candidate_place,"
					  "candidate_frame,probability,log_likelihood,tentative_loop");
		while (csv.next())
		{
			RunCandidate c;
			c.stream = csv.text(0);
			c.frame = csv.index(1);
			c.timestamp_s = csv.real(2);
			c.rank = csv.index(6);
			if (c.rank > 0)
			{
				c.candidate_frame = csv.index(8);
				c.probability = csv.real(9);
			}
			run.candidates.push_back(c);
		}
	}
	const fs::path report = fs::path(dir) / "report.json";
	if (fs::exists(report))
	{
		std::ifstream in(report);
		std::stringstream ss;
		ss << in.rdbuf();
		run.rawlog = reportString(ss.str(), "rawlog");
		run.ground_truth = reportString(ss.str(), "ground_truth");
		run.config = reportString(ss.str(), "config");
	}
	return run;
}

}  // namespace placerec
