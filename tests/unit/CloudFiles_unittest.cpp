/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>

#include "TestData.h"

#include <algorithm>
#include <cstring>

using namespace placerec;
using namespace placerec::test;

namespace
{
const std::vector<Eigen::Vector4f> kPoints = {
	{1.5f, 2.0f, -0.25f, 0.5f}, {-10.0f, 4.75f, 1.0f, 0.125f}, {30.0f, -0.5f, 2.5f, 1.0f}};

std::string pcdHeader(size_t declared, const char* data)
{
	return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
		   "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
		std::to_string(declared) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(declared) +
		"\nDATA " + data + "\n";
}

std::string asciiRows(size_t n)
{
	std::string s;
	for (size_t i = 0; i < n; i++)
		s += std::to_string(kPoints[i][0]) + " " + std::to_string(kPoints[i][1]) + " " +
			std::to_string(kPoints[i][2]) + " " + std::to_string(kPoints[i][3]) + "\n";
	return s;
}

std::string binaryRows(size_t n)
{
	return std::string(reinterpret_cast<const char*>(kPoints.data()), n * sizeof(Eigen::Vector4f));
}

void expectThePoints(const LidarCloud& c, bool with_intensity)
{
	ASSERT_EQ(c.size(), kPoints.size());
	EXPECT_EQ(c.hasIntensity(), with_intensity);
	for (size_t i = 0; i < c.size(); i++)
	{
		EXPECT_FLOAT_EQ(c.points_sensor[i].x(), kPoints[i][0]);
		EXPECT_FLOAT_EQ(c.points_sensor[i].y(), kPoints[i][1]);
		EXPECT_FLOAT_EQ(c.points_sensor[i].z(), kPoints[i][2]);
		if (with_intensity) EXPECT_FLOAT_EQ(c.intensity[i], kPoints[i][3]);
	}
}

std::string errorOf(const std::string& path)
{
	try
	{
		readCloudFile(path);
	}
	catch (const InputError& e)
	{
		return e.what();
	}
	return "(no error)";
}
}  // namespace

TEST(CloudFiles, ReadsPcdAsciiAndBinary)
{
	TempDir dir;
	writeFile(dir.file("a.pcd"), pcdHeader(3, "ascii") + asciiRows(3));
	writeFile(dir.file("b.pcd"), pcdHeader(3, "binary") + binaryRows(3));
	expectThePoints(readCloudFile(dir.file("a.pcd")), true);
	expectThePoints(readCloudFile(dir.file("b.pcd")), true);
}

TEST(CloudFiles, ReadsPlyAndKittiBin)
{
	TempDir dir;
	std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
					  "property float z\nend_header\n";
	for (const auto& p : kPoints)
		ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
	writeFile(dir.file("c.ply"), ply);
	expectThePoints(readCloudFile(dir.file("c.ply")), false);
	writeFile(dir.file("d.bin"), binaryRows(3));
	writeFile(dir.file("e.BIN"), binaryRows(3));
	expectThePoints(readCloudFile(dir.file("e.BIN")), true);
	expectThePoints(readCloudFile(dir.file("d.bin")), true);
}

TEST(CloudFiles, PcdWithFewerPointsThanItsHeaderClaimsIsAnError)
{
	TempDir dir;
	writeFile(dir.file("short_binary.pcd"), pcdHeader(3, "binary") + binaryRows(2));
	writeFile(dir.file("short_ascii.pcd"), pcdHeader(3, "ascii") + asciiRows(2));
	for (const auto* name : {"short_binary.pcd", "short_ascii.pcd"})
	{
		const std::string msg = errorOf(dir.file(name));
		EXPECT_NE(msg.find(dir.file(name)), std::string::npos) << msg;
		EXPECT_TRUE(msg.find("fewer points") != std::string::npos || msg.find("truncated") != std::string::npos)
			<< msg;
	}
}

TEST(CloudFiles, UnknownMissingAndMalformedFilesAreErrors)
{
	TempDir dir;
	writeFile(dir.file("x.xyz"), "1 2 3\n");
	EXPECT_NE(errorOf(dir.file("x.xyz")).find("unknown point-cloud file type"), std::string::npos);
	EXPECT_NE(errorOf(dir.file("none.pcd")).find("does not exist"), std::string::npos);
	writeFile(dir.file("junk.pcd"), "not a pcd at all\n");
	EXPECT_NE(errorOf(dir.file("junk.pcd")).find(dir.file("junk.pcd")), std::string::npos);
	writeFile(dir.file("junk.ply"), "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n");
	EXPECT_NE(errorOf(dir.file("junk.ply")).find(dir.file("junk.ply")), std::string::npos);
}

// Found by the CloudFiles fuzz target: a header whose WIDTH is misspelt
// declares no points, and PCL's conversion indexed the empty point vector;
// a field wider than the point it is in would be read past its point.
TEST(CloudFiles, HeadersThatDeclareNoPointsOrFieldsOutsideAPointAreHandled)
{
	TempDir dir;
	std::string no_width = pcdHeader(3, "ascii") + asciiRows(3);
	no_width.replace(no_width.find("WIDTH"), 5, "WiDTH");
	writeFile(dir.file("no_width.pcd"), no_width);
	try
	{
		EXPECT_EQ(readCloudFile(dir.file("no_width.pcd")).size(), 0u) << "no points declared, none read";
	}
	catch (const InputError& e)
	{
		EXPECT_NE(std::string(e.what()).find(dir.file("no_width.pcd")), std::string::npos) << e.what();
	}
	// x declared 8 bytes wide (a double) in a point of 4-byte fields whose
	// last field then ends beyond the point.
	std::string wide = pcdHeader(3, "binary") + binaryRows(3);
	wide.replace(wide.find("SIZE 4 4 4 4"), 12, "SIZE 4 4 4 8");
	wide.replace(wide.find("TYPE F F F F"), 12, "TYPE F F F F");
	writeFile(dir.file("wide.pcd"), wide);
	const std::string msg = errorOf(dir.file("wide.pcd"));
	EXPECT_NE(msg.find(dir.file("wide.pcd")), std::string::npos) << msg;
}

// Found by the CloudFiles fuzz target: PCL takes any line whose first word
// starts with a keyword as that keyword (`SIZE0` is SIZE), reads on past
// DATA while the lines look like header lines, allocates its points at
// POINTS from the fields sized so far and writes them by the layout it has
// at the end (the heap corrupted under fuzzing): a header must be as the
// format defines it before PCL sees the file.
TEST(CloudFiles, PcdHeadersPclWouldMisreadAreRefusedBeforeItReadsThem)
{
	TempDir dir;
	const auto refused = [&](const std::string& name, const std::string& content, const char* says) {
		writeFile(dir.file(name), content);
		const std::string msg = errorOf(dir.file(name));
		EXPECT_NE(msg.find(dir.file(name)), std::string::npos) << name << ": " << msg;
		EXPECT_NE(msg.find(says), std::string::npos) << name << ": " << msg;
	};
	const auto with = [](std::string s, const std::string& from, const std::string& to) {
		return s.replace(s.find(from), from.size(), to);
	};
	const std::string ascii = pcdHeader(3, "ascii") + asciiRows(3);
	const std::string binary = pcdHeader(3, "binary") + binaryRows(3);

	refused("size0.pcd", with(ascii, "SIZE 4 4 4 4", "SIZE0 4 0 5555555555555555555550 5"), "unknown header line 'SIZE0'");
	refused("huge_size.pcd", with(ascii, "SIZE 4 4 4 4", "SIZE 4 4 4 5555555555555555555550"), "SIZE value");
	refused("negative_size.pcd", with(binary, "SIZE 4 4 4 4", "SIZE 4 4 4 -4"), "SIZE value '-4'");
	refused("negative_width.pcd", with(ascii, "WIDTH 3", "WIDTH -1"), "WIDTH value '-1'");
	refused("count_word.pcd", with(ascii, "COUNT 1 1 1 1", "COUNT 1 1 1 x"), "COUNT value 'x'");
	refused("points_after_data.pcd", pcdHeader(3, "binary") + "POINTS 4000000000\n" + binaryRows(3),
			"PCL reads as a header line");
	refused("points_before_sizes.pcd",
			"VERSION 0.7\nFIELDS x y z\nPOINTS 3\nSIZE 8 8 8\nTYPE F F F\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n",
			"no SIZE line before POINTS");
	refused("twice.pcd", with(ascii, "TYPE F F F F\n", "TYPE F F F F\nSIZE 8 8 8 8\n"), "out of the format's order");
	refused("no_type.pcd", with(ascii, "TYPE F F F F\n", ""), "no TYPE line");
	refused("float_of_2.pcd", with(ascii, "SIZE 4 4 4 4", "SIZE 4 4 4 2"), "are no number type");
	refused("fewer_sizes.pcd", with(ascii, "SIZE 4 4 4 4", "SIZE 4 4 4"), "SIZE has 3 values for 4 fields");
	refused("points_not_width.pcd", with(ascii, "POINTS 3", "POINTS 2"), "is not POINTS");
	refused("blank_line.pcd", with(ascii, "HEIGHT 1\n", "HEIGHT 1\n \n"), "blank line");
	refused("data_without_type.pcd", with(ascii, "DATA ascii", "DATA"), "DATA is not one of");
	refused("huge_points.pcd", with(with(ascii, "WIDTH 3", "WIDTH 4000000"), "POINTS 3", "POINTS 4000000"),
			"bytes of points");

	// The well-formed files around these still read, with or without the
	// optional header lines.
	writeFile(dir.file("good.pcd"), binary);
	expectThePoints(readCloudFile(dir.file("good.pcd")), true);
	writeFile(dir.file("no_viewpoint.pcd"), with(with(ascii, "VIEWPOINT 0 0 0 1 0 0 0\n", ""), "COUNT 1 1 1 1\n", ""));
	expectThePoints(readCloudFile(dir.file("no_viewpoint.pcd")), true);
	writeFile(dir.file("crlf.pcd"), "# a comment\r\nVERSION 0.7\r\nFIELDS x y z intensity\r\nSIZE 4 4 4 4\r\n"
									"TYPE F F F F\r\nWIDTH 3\r\nHEIGHT 1\r\nPOINTS 3\r\nDATA ascii\r\n" +
									asciiRows(3));
	expectThePoints(readCloudFile(dir.file("crlf.pcd")), true);
}

namespace
{
/** The points as binary PLY values of `type` (float or double), in the
 * byte order asked for. */
template <class T>
std::string plyBinaryRows(bool big_endian, size_t n, bool with_intensity)
{
	std::string s;
	for (size_t i = 0; i < n; i++)
		for (int k = 0; k < (with_intensity ? 4 : 3); k++)
		{
			const T v = T(kPoints[i][k]);
			char bytes[sizeof(T)];
			std::memcpy(bytes, &v, sizeof(T));
			if (big_endian) std::reverse(bytes, bytes + sizeof(T));
			s.append(bytes, sizeof(T));
		}
	return s;
}
}  // namespace

// PLY is read by the project's own parser (PCL's corrupted the heap under
// fuzzing): both byte orders, any scalar type, other elements before the
// vertices (skipped, lists included), and every malformed header or short
// file refused by name.
TEST(CloudFiles, PlyOfEitherByteOrderAndOtherElementsIsRead)
{
	TempDir dir;
	const std::string props = "property float x\nproperty float y\nproperty float z\nproperty float intensity\n";
	writeFile(dir.file("le.ply"), "ply\nformat binary_little_endian 1.0\ncomment made by a test\nelement vertex 3\n" +
									  props + "end_header\n" + plyBinaryRows<float>(false, 3, true));
	expectThePoints(readCloudFile(dir.file("le.ply")), true);
	writeFile(dir.file("be.ply"), "ply\r\nformat binary_big_endian 1.0\r\nelement vertex 3\r\n" +
									  std::string("property double x\nproperty double y\nproperty double z\n") +
									  "end_header\n" + plyBinaryRows<double>(true, 3, false));
	expectThePoints(readCloudFile(dir.file("be.ply")), false);

	// A face element first: two faces of 3 and 4 uchar-counted int indices.
	std::string faces;
	for (const uint8_t count : {3, 4})
	{
		faces.push_back(char(count));
		for (int32_t k = 0; k < count; k++) faces.append(reinterpret_cast<const char*>(&k), 4);
	}
	writeFile(dir.file("faces.ply"), "ply\nformat binary_little_endian 1.0\nelement face 2\n"
									 "property list uchar int vertex_indices\nelement vertex 3\n" +
										 props + "end_header\n" + faces + plyBinaryRows<float>(false, 3, true));
	expectThePoints(readCloudFile(dir.file("faces.ply")), true);
	writeFile(dir.file("faces.txt.ply"), "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\n"
										 "element vertex 3\n" + props + "end_header\n3 0 1 2\n" + asciiRows(3));
	expectThePoints(readCloudFile(dir.file("faces.txt.ply")), true);
}

TEST(CloudFiles, MalformedOrShortPlyFilesAreRefusedByName)
{
	TempDir dir;
	const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
							 "property float x\nproperty float y\nproperty float z\nproperty float intensity\n";
	const std::string rows = plyBinaryRows<float>(false, 3, true);
	const std::vector<std::pair<std::string, std::string>> cases = {
		{"not_ply", "plx\n" + head.substr(4) + "end_header\n" + rows},
		{"no_end", head},
		{"short", head + "end_header\n" + rows.substr(0, rows.size() - 5)},
		{"huge_count", "ply\nformat binary_little_endian 1.0\nelement vertex 4294967295\nproperty float x\n"
					   "property float y\nproperty float z\nend_header\n" + rows},
		{"too_many", "ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nproperty float x\nend_header\n"},
		{"bad_type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n"},
		{"orphan_property", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n1\n"},
		{"unknown_keyword", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n1\n"},
		{"bad_format", "ply\nformat binary_middle_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n"},
		{"no_xyz", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"},
		{"not_a_number", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
						 "property float z\nend_header\n1 2 three\n"},
		{"long_list", "ply\nformat ascii 1.0\nelement face 1\nproperty list uint int v\nelement vertex 1\n"
					  "property float x\nproperty float y\nproperty float z\nend_header\n4000000000 1\n1 2 3\n"},
	};
	for (const auto& [name, content] : cases)
	{
		const std::string path = dir.file(name + ".ply");
		writeFile(path, content);
		const std::string msg = errorOf(path);
		EXPECT_NE(msg.find(path), std::string::npos) << name << ": " << msg;
		EXPECT_NE(msg.find("PLY"), std::string::npos) << name << ": " << msg;
	}
}
