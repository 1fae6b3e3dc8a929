/* Multi-sensor place recognition (placerec). */
// PLY point clouds, read by the project rather than by PCL: PCL's PLY
// parser corrupted the heap on malformed headers that its fuzzing met
// (share/doc/hardening.md), where nothing of it can be instrumented.
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>

#include "DecimalCount.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace placerec
{
namespace
{
enum class PlyEncoding
{
	Ascii,
	BinaryLittleEndian,
	BinaryBigEndian
};

/** A scalar type of the format, by its size and how its bytes read. */
enum class PlyScalar : uint8_t
{
	Int8,
	Uint8,
	Int16,
	Uint16,
	Int32,
	Uint32,
	Float32,
	Float64
};

struct PlyProperty
{
	std::string name;
	PlyScalar type = PlyScalar::Float32;
	bool is_list = false;
	PlyScalar count_type = PlyScalar::Uint8;  ///< a list's length
};

struct PlyElement
{
	std::string name;
	uint64_t count = 0;
	std::vector<PlyProperty> properties;
};

struct PlyHeader
{
	PlyEncoding encoding = PlyEncoding::Ascii;
	std::vector<PlyElement> elements;
	uint64_t data_offset = 0;  ///< the byte after end_header's line
};

size_t sizeOf(PlyScalar t)
{
	constexpr size_t kBytes[] = {1, 1, 2, 2, 4, 4, 4, 8};  // in PlyScalar's order
	return kBytes[size_t(t)];
}

bool scalarNamed(const std::string& name, PlyScalar& out)
{
	static const std::pair<const char*, PlyScalar> names[] = {
	    {"char", PlyScalar::Int8},      {"int8", PlyScalar::Int8},       {"uchar", PlyScalar::Uint8},
	    {"uint8", PlyScalar::Uint8},    {"short", PlyScalar::Int16},     {"int16", PlyScalar::Int16},
	    {"ushort", PlyScalar::Uint16},  {"uint16", PlyScalar::Uint16},   {"int", PlyScalar::Int32},
	    {"int32", PlyScalar::Int32},    {"uint", PlyScalar::Uint32},     {"uint32", PlyScalar::Uint32},
	    {"float", PlyScalar::Float32},  {"float32", PlyScalar::Float32}, {"double", PlyScalar::Float64},
	    {"float64", PlyScalar::Float64}};
	for (const auto& [n, t] : names)
		if (name == n)
		{
			out = t;
			return true;
		}
	return false;
}

constexpr size_t kMostHeaderBytes = size_t(1) << 20;

PlyHeader readHeader(const std::string& path, std::istream& in)
{
	auto bad = [&](const std::string& what) { return InputError(path, "not a readable PLY file: " + what); };
	PlyHeader h;
	std::string line;
	size_t line_no = 0, read = 0;
	bool format_seen = false;
	auto nextLine = [&]()
	{
		if (!std::getline(in, line)) throw bad("the header ends before end_header");
		read += line.size() + 1;
		if (read > kMostHeaderBytes) throw bad("a header longer than 1 MB");
		if (!line.empty() && line.back() == '\r') line.pop_back();
		line_no++;
	};
	nextLine();
	if (line != "ply") throw bad("the first line is not 'ply'");
	for (;;)
	{
		nextLine();
		std::istringstream words(line);
		std::vector<std::string> w;
		for (std::string t; words >> t;) w.push_back(t);
		const std::string at = " (header line " + std::to_string(line_no) + ")";
		if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
		if (w[0] == "end_header") break;
		if (w[0] == "format")
		{
			if (w.size() != 3 || (w[2] != "1.0" && w[2] != "1"))
				throw bad("the format line is not 'format ENCODING 1.0'" + at);
			if (w[1] == "ascii")
				h.encoding = PlyEncoding::Ascii;
			else if (w[1] == "binary_little_endian")
				h.encoding = PlyEncoding::BinaryLittleEndian;
			else if (w[1] == "binary_big_endian")
				h.encoding = PlyEncoding::BinaryBigEndian;
			else
				throw bad("unknown encoding '" + w[1].substr(0, 32) + "'" + at);
			format_seen = true;
		}
		else if (w[0] == "element")
		{
			PlyElement e;
			const std::optional<uint64_t> count =
				w.size() == 3 ? decimalCount(w[2], std::numeric_limits<uint32_t>::max()) : std::nullopt;
			if (!count)
				throw bad("an element line is not 'element NAME COUNT' with a count below 2^32" + at);
			e.count = *count;
			e.name = w[1];
			h.elements.push_back(std::move(e));
		}
		else if (w[0] == "property")
		{
			if (h.elements.empty()) throw bad("a property before any element" + at);
			PlyProperty p;
			const bool list = w.size() == 5 && w[1] == "list";
			if (list)
			{
				p.is_list = true;
				if (!scalarNamed(w[2], p.count_type) || !scalarNamed(w[3], p.type))
					throw bad("unknown type in '" + line.substr(0, 64) + "'" + at);
				p.name = w[4];
			}
			else if (w.size() == 3 && scalarNamed(w[1], p.type))
				p.name = w[2];
			else
				throw bad("a property line is not 'property TYPE NAME' or 'property list TYPE TYPE NAME'" +
				          at);
			h.elements.back().properties.push_back(std::move(p));
		}
		else
			throw bad("unknown header keyword '" + w[0].substr(0, 32) + "'" + at);
	}
	if (!format_seen) throw bad("no format line");
	h.data_offset = read;
	return h;
}

/** Values of the data, in file order, whatever the encoding; a value that
 * is missing or not a number is an InputError naming the item it is of. */
class PlyValues
{
 public:
	PlyValues(const std::string& path, std::istream& in, PlyEncoding encoding, uint64_t data_bytes)
	    : m_path(path), m_in(in), m_encoding(encoding), m_data_bytes(data_bytes)
	{
	}

	/** The item the next values are of (for the messages; `element` is the
	 * header's, which outlives the values). */
	void at(const std::string& element, uint64_t index)
	{
		m_element = &element;
		m_index = index;
	}

	/** A scalar property's value; a list is read past (0). */
	double property(const PlyProperty& p)
	{
		if (!p.is_list) return next(p.type);
		const double length = next(p.count_type);
		if (!(length >= 0) || length > double(m_data_bytes))
			throw InputError(m_path, "PLY list of " + where() + " has an impossible length");
		for (uint64_t k = 0; k < uint64_t(length); k++) next(p.type);
		return 0;
	}

 private:
	double next(PlyScalar type)
	{
		if (m_encoding == PlyEncoding::Ascii)
		{
			std::string token;
			if (!(m_in >> token)) throw truncated();
			// "nan" and "inf" are numbers here: drivers write them for
			// beams without a return, and the cloud's users drop them.
			char* end = nullptr;
			const double v = std::strtod(token.c_str(), &end);
			if (end == token.c_str() || *end != '\0')
				throw InputError(
				    m_path, "PLY value '" + token.substr(0, 32) + "' of " + where() + " is not a number");
			return v;
		}
		unsigned char bytes[8];
		const size_t n = sizeOf(type);
		if (!m_in.read(reinterpret_cast<char*>(bytes), std::streamsize(n))) throw truncated();
		if (m_encoding == PlyEncoding::BinaryBigEndian) std::reverse(bytes, bytes + n);
		return decode(type, bytes);
	}

	std::string where() const
	{
		return (m_element ? *m_element : std::string("item")) + " " + std::to_string(m_index);
	}

	InputError truncated() const
	{
		return InputError(m_path, "PLY file ends inside " + where() +
		                              " (truncated? it holds fewer points than its header declares)");
	}

	static double decode(PlyScalar type, const unsigned char* b)
	{
		auto as = [&](auto v)
		{
			std::memcpy(&v, b, sizeof(v));
			return double(v);
		};
		// clang-format off
		switch (type)
		{
			case PlyScalar::Int8: return as(int8_t{});
			case PlyScalar::Uint8: return as(uint8_t{});
			case PlyScalar::Int16: return as(int16_t{});
			case PlyScalar::Uint16: return as(uint16_t{});
			case PlyScalar::Int32: return as(int32_t{});
			case PlyScalar::Uint32: return as(uint32_t{});
			case PlyScalar::Float32: return as(float{});
			case PlyScalar::Float64: return as(double{});
		}
		// clang-format on
		return 0;
	}

	const std::string& m_path;
	std::istream& m_in;
	PlyEncoding m_encoding;
	uint64_t m_data_bytes;
	const std::string* m_element = nullptr;
	uint64_t m_index = 0;
};

/** The least bytes an item of `e` takes in the file (lists empty; ASCII at
 * least two characters a value), so a count can be checked against the
 * file before anything is allocated for it. */
uint64_t leastItemBytes(const PlyElement& e, PlyEncoding encoding)
{
	uint64_t bytes = 0;
	for (const auto& p : e.properties)
		bytes += encoding == PlyEncoding::Ascii ? 2 : sizeOf(p.is_list ? p.count_type : p.type);
	return bytes;
}

int indexOf(const PlyElement& e, const char* name)
{
	for (size_t k = 0; k < e.properties.size(); k++)
		if (e.properties[k].name == name && !e.properties[k].is_list) return int(k);
	return -1;
}
}  // namespace

LidarCloud readPlyFile(const std::string& path)
{
	std::ifstream in(path, std::ios::binary);
	if (!in) throw InputError(path, "cannot open the PLY file");
	const PlyHeader h = readHeader(path, in);
	std::error_code ec;
	const uint64_t file_bytes = std::filesystem::file_size(path, ec);
	if (ec) throw InputError(path, "cannot tell the PLY file's size: " + ec.message());
	const uint64_t data_bytes = file_bytes > h.data_offset ? file_bytes - h.data_offset : 0;

	const auto vertex = std::find_if(h.elements.begin(), h.elements.end(),
	                                 [](const PlyElement& e) { return e.name == "vertex"; });
	if (vertex == h.elements.end()) throw InputError(path, "PLY file has no vertex element");
	const int ix = indexOf(*vertex, "x"), iy = indexOf(*vertex, "y"), iz = indexOf(*vertex, "z");
	const int ii = indexOf(*vertex, "intensity");
	if (ix < 0 || iy < 0 || iz < 0) throw InputError(path, "PLY file has no x, y, z vertex properties");

	// Every element up to the vertices must fit in the file, and is read
	// (skipped) in order: the format has no index.
	uint64_t least = 0;
	for (auto e = h.elements.begin(); e <= vertex; ++e)
	{
		least += e->count * leastItemBytes(*e, h.encoding);
		if (least > data_bytes)
			throw InputError(path, "PLY header declares " + std::to_string(e->count) + " " + e->name +
			                           (e->name == "vertex" ? "" : " items before its vertices") +
			                           " but the file holds only " + std::to_string(data_bytes) +
			                           " bytes of data");
	}

	PlyValues values(path, in, h.encoding, data_bytes);
	for (auto e = h.elements.begin(); e < vertex; ++e)
		for (uint64_t n = 0; n < e->count; n++)
		{
			values.at(e->name, n);
			for (const auto& p : e->properties) values.property(p);
		}

	LidarCloud cloud;
	cloud.reserve(size_t(vertex->count), ii >= 0, false);
	std::vector<double> item(vertex->properties.size());
	for (uint64_t n = 0; n < vertex->count; n++)
	{
		values.at(vertex->name, n);
		for (size_t k = 0; k < vertex->properties.size(); k++)
			item[k] = values.property(vertex->properties[k]);
		cloud.points_sensor.emplace_back(float(item[size_t(ix)]), float(item[size_t(iy)]),
		                                 float(item[size_t(iz)]));
		if (ii >= 0) cloud.intensity.push_back(float(item[size_t(ii)]));
	}
	return cloud;
}

}  // namespace placerec
