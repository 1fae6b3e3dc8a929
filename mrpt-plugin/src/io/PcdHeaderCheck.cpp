/* Multi-sensor place recognition (placerec). */
#include "PcdHeaderCheck.h"

#include "DecimalCount.h"

#include <placerec/io/InputError.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace placerec
{
namespace
{
/** The header's keywords in the order the format gives them. */
enum class PcdKeyword
{
	Version,
	Fields,
	Size,
	Type,
	Count,
	Width,
	Height,
	Viewpoint,
	Points,
	Data
};

struct KeywordSpelling
{
	PcdKeyword keyword;
	const char* text;
	bool required;
};

constexpr std::array<KeywordSpelling, 11> kKeywords = {{{PcdKeyword::Version, "VERSION", false},
                                                        {PcdKeyword::Fields, "FIELDS", true},
                                                        {PcdKeyword::Fields, "COLUMNS", true},  // before v0.7
                                                        {PcdKeyword::Size, "SIZE", true},
                                                        {PcdKeyword::Type, "TYPE", true},
                                                        {PcdKeyword::Count, "COUNT", false},
                                                        {PcdKeyword::Width, "WIDTH", false},
                                                        {PcdKeyword::Height, "HEIGHT", false},
                                                        {PcdKeyword::Viewpoint, "VIEWPOINT", false},
                                                        {PcdKeyword::Points, "POINTS", true},
                                                        {PcdKeyword::Data, "DATA", true}}};

const KeywordSpelling* exactKeyword(const std::string& word)
{
	for (const auto& k : kKeywords)
		if (word == k.text) return &k;
	return nullptr;
}

/** What PCL takes for a header line: a first word that starts with a
 * keyword, or a comment. */
bool pclReadsAsHeader(const std::string& word)
{
	if (word.empty()) return false;
	if (word[0] == '#') return true;
	return std::any_of(kKeywords.begin(), kKeywords.end(),
	                   [&](const KeywordSpelling& k) { return word.rfind(k.text, 0) == 0; });
}

class PcdHeaderReader
{
 public:
	explicit PcdHeaderReader(const std::string& path) : m_path(path) {}

	InputError error(const std::string& what) const
	{
		return InputError(m_path, "not a PCD file PCL reads safely: " + what + " (header line " +
		                              std::to_string(m_line) + ")");
	}

	/** A count: decimal digits only, at most `most`. */
	uint64_t whole(const std::string& keyword, const std::string& token, uint64_t most) const
	{
		const std::optional<uint64_t> v = decimalCount(token, most);
		if (!v)
			throw error(keyword + " value '" + token.substr(0, 32) + "' is not a whole number from 0 to " +
						std::to_string(most));
		return *v;
	}

	void check(std::istream& in, uint64_t file_bytes)
	{
		constexpr uint64_t kMostPoints = 0xFFFFFFFFull;  // PCL's width and height are 32-bit
		constexpr uint64_t kMostCount = 1u << 20;
		constexpr size_t kMostHeaderBytes = size_t(1) << 20;
		int next = 0;  // the first keyword (by order) that may come
		size_t fields = 0, read = 0;
		std::vector<uint64_t> sizes, counts;
		uint64_t width = 0, height = 0, points = 0;
		bool width_seen = false, height_seen = false;
		std::string line;
		while (std::getline(in, line))
		{
			m_line++;
			if ((read += line.size() + 1) > kMostHeaderBytes) throw error("a header longer than 1 MB");
			if (line.empty()) continue;  // PCL skips it too
			std::istringstream words(line);
			std::vector<std::string> w;
			for (std::string t; words >> t;) w.push_back(t);
			if (!w.empty() && w[0][0] == '#') continue;
			if (w.empty()) throw error("a blank line inside the header");
			if (std::any_of(line.begin(), line.end(),
			                [](char c)
			                {
				                return c != '\t' && c != '\r' &&
				                       (static_cast<unsigned char>(c) < 0x20 ||
				                        static_cast<unsigned char>(c) > 0x7e);
			                }))
				throw error("a control or non-ASCII character in a header line");
			const KeywordSpelling* k = exactKeyword(w[0]);
			if (!k) throw error("unknown header line '" + w[0].substr(0, 32) + "'");
			const int at = int(k->keyword);
			if (at < next) throw error(std::string(k->text) + " out of the format's order, or given twice");
			for (const auto& skipped : kKeywords)
				if (skipped.required && int(skipped.keyword) >= next && int(skipped.keyword) < at)
					throw error(std::string("no ") + skipped.text + " line before " + k->text);
			next = at + 1;
			const size_t values = w.size() - 1;
			const auto perField = [&](const char* name)
			{
				if (values != fields)
					throw error(std::string(name) + " has " + std::to_string(values) + " values for " +
					            std::to_string(fields) + " fields");
			};
			switch (k->keyword)
			{
				case PcdKeyword::Version:
					break;
				case PcdKeyword::Fields:
					fields = values;
					if (!fields) throw error("no fields");
					break;
				case PcdKeyword::Size:
					perField("SIZE");
					for (size_t i = 1; i <= values; i++) sizes.push_back(whole("SIZE", w[i], 8));
					break;
				case PcdKeyword::Type:
					perField("TYPE");
					for (size_t i = 1; i <= values; i++)
					{
						const uint64_t s = sizes[i - 1];
						const bool fits =
						    (w[i] == "F" && (s == 4 || s == 8)) ||
						    ((w[i] == "I" || w[i] == "U") && (s == 1 || s == 2 || s == 4 || s == 8));
						if (!fits)
							throw error("field " + std::to_string(i) + "'s TYPE '" + w[i].substr(0, 8) +
							            "' and SIZE " + std::to_string(s) + " are no number type");
					}
					break;
				case PcdKeyword::Count:
					perField("COUNT");
					for (size_t i = 1; i <= values; i++)
						if (counts.emplace_back(whole("COUNT", w[i], kMostCount)) == 0)
							throw error("a COUNT of 0");
					break;
				case PcdKeyword::Width:
					if (values != 1) throw error("WIDTH takes one value");
					width = whole("WIDTH", w[1], kMostPoints), width_seen = true;
					break;
				case PcdKeyword::Height:
					if (values != 1) throw error("HEIGHT takes one value");
					height = whole("HEIGHT", w[1], kMostPoints), height_seen = true;
					break;
				case PcdKeyword::Viewpoint:
					if (values != 7) throw error("VIEWPOINT takes 7 values (tx ty tz qw qx qy qz)");
					break;
				case PcdKeyword::Points:
					if (values != 1) throw error("POINTS takes one value");
					points = whole("POINTS", w[1], kMostPoints);
					break;
				case PcdKeyword::Data:
					if (values != 1 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
						throw error("DATA is not one of ascii, binary, binary_compressed");
					afterData(in);
					checkSizes(sizes, counts, width_seen ? width : points, height_seen ? height : 1, points,
					           file_bytes);
					return;
			}
		}
		throw error("the header ends before its DATA line");
	}

 private:
	/** PCL reads on after DATA while a line looks like a header line to it
	 * (a binary body can begin `POINTS 4000000000`). */
	void afterData(std::istream& in)
	{
		std::string line;
		while (std::getline(in, line))
		{
			m_line++;
			if (line.empty()) continue;
			std::istringstream words(line);
			std::string first;
			words >> first;
			if (!pclReadsAsHeader(first)) return;
			if (first[0] != '#')
				throw error("the data after DATA begins with what PCL reads as a header line");
		}
	}

	void checkSizes(const std::vector<uint64_t>& sizes, const std::vector<uint64_t>& counts, uint64_t width,
	                uint64_t height, uint64_t points, uint64_t file_bytes) const
	{
		if (width * height != points)
			throw error("WIDTH x HEIGHT (" + std::to_string(width) + " x " + std::to_string(height) +
			            ") is not POINTS (" + std::to_string(points) + ")");
		long double point_bytes = 0;
		for (size_t i = 0; i < sizes.size(); i++)
			point_bytes += (long double)(sizes[i]) * (counts.empty() ? 1 : counts[i]);
		const long double declared = point_bytes * (long double)(points);
		if (declared > 128.0L * (long double)(file_bytes) + 4096.0L)
			throw InputError(m_path, "PCD header declares " + std::to_string((unsigned long long)(declared)) +
			                             " bytes of points, more than a " + std::to_string(file_bytes) +
			                             "-byte file can hold (corrupt header?)");
	}

	const std::string& m_path;
	size_t m_line = 0;
};
}  // namespace

void checkPcdHeader(const std::string& path)
{
	std::error_code ec;
	const uint64_t file_bytes = std::filesystem::file_size(path, ec);
	if (ec) throw InputError(path, "cannot tell the PCD file's size: " + ec.message());
	std::ifstream in(path, std::ios::binary);
	if (!in) throw InputError(path, "cannot open the PCD file");
	PcdHeaderReader(path).check(in, file_bytes);
}

}  // namespace placerec
