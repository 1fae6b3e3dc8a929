/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <placerec/io/InputError.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/RawlogWriter.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
std::vector<RawlogItem> readAll(const std::string& path)
{
	RawlogReader r(path);
	std::vector<RawlogItem> items;
	RawlogItem it;
	while (r.next(it)) items.push_back(it);
	EXPECT_DOUBLE_EQ(r.progress(), 1.0);
	return items;
}

/** The sensory-frame rawlog of mrpt-common: 2D scans and odometry actions. */
const char* kSensoryFrameRawlog = "2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";

/** Writes the uncompressed bytes of a (possibly gz) rawlog to `out`. */
void decompress(const std::string& in, const std::string& out)
{
	mrpt::io::CFileGZInputStream f(in);
	std::ofstream o(out, std::ios::binary);
	char buf[65536];
	size_t n;
	while ((n = f.Read(buf, sizeof(buf))) > 0) o.write(buf, n);
}
}  // namespace

TEST(RawlogReader, ReadsTheObservationsOnlyFormat)
{
	const auto items = readAll(mrptDataset("test_velodyne_VLP16.rawlog"));
	ASSERT_EQ(items.size(), 1u);
	EXPECT_TRUE(std::dynamic_pointer_cast<mrpt::obs::CObservationVelodyneScan>(items[0].observation));
	EXPECT_FALSE(items[0].grouped);
}

TEST(RawlogReader, UnrollsSensoryFramesAndActionCollections)
{
	const auto items = readAll(mrptDataset(kSensoryFrameRawlog));
	size_t actions = 0, observations = 0;
	for (const auto& it : items)
	{
		actions += it.action != nullptr;
		observations += it.observation != nullptr;
		EXPECT_TRUE(it.grouped);
	}
	// `placerec-rawlog info` and rawlog-edit --info agree: 224 odometry
	// actions and 225 laser scans in 449 entries.
	EXPECT_EQ(actions, 224u);
	EXPECT_EQ(observations, 225u);
	EXPECT_EQ(items.back().entry_index, 448u);
}

TEST(RawlogReader, PlainAndGzCompressedRawlogsReadAlike)
{
	TempDir dir;
	const std::string plain = dir.file("plain.rawlog");
	decompress(mrptDataset("test_velodyne_VLP16.rawlog"), plain);
	const std::string gz = dir.file("gz.rawlog");
	{
		RawlogWriter w(gz);
		for (const auto& it : readAll(plain)) w.write(*it.observation);
		w.close();
	}
	ASSERT_NE(readFile(plain).substr(0, 2), readFile(gz).substr(0, 2)) << "one should be gzip";
	const auto a = readAll(plain), b = readAll(gz);
	ASSERT_EQ(a.size(), b.size());
	const auto ca = lidarCloudFromObservation(*a[0].observation, LidarReadingOptions{});
	const auto cb = lidarCloudFromObservation(*b[0].observation, LidarReadingOptions{});
	EXPECT_EQ(ca->points_sensor, cb->points_sensor);
}

// The progress of a compressed rawlog is the share of the file on disk
// read, not the uncompressed offset over the size on disk (which ran past
// 100% half way through a soak's 600 MB rawlog).
TEST(RawlogReader, ProgressOfACompressedRawlogIsTheShareOfTheFileRead)
{
	TempDir dir;
	const std::string gz = dir.file("odometry.rawlog");
	const size_t n = 50000;
	{
		// Poses of random doubles: they compress to about two thirds.
		std::mt19937 rng(3);
		std::uniform_real_distribution<double> u(-100, 100);
		RawlogWriter w(gz);
		for (size_t i = 0; i < n; i++)
		{
			mrpt::obs::CObservationOdometry o;
			o.odometry = mrpt::poses::CPose2D(u(rng), u(rng), u(rng) / 100);
			o.timestamp = mrpt::Clock::fromDouble(double(i));
			w.write(o);
		}
		w.close();
	}
	const double compressed = double(std::filesystem::file_size(gz));
	decompress(gz, dir.file("plain.rawlog"));
	const double uncompressed = double(std::filesystem::file_size(dir.file("plain.rawlog")));
	ASSERT_GT(uncompressed, 1.2 * compressed) << "the file is compressed";
	ASSERT_GT(compressed, 1e6) << "much larger than zlib's read buffer";
	RawlogReader r(gz);
	RawlogItem item;
	for (size_t i = 0; i < n / 2; i++) ASSERT_TRUE(r.next(item));
	std::cout << "half the entries read: progress " << r.progress() << " (uncompressed offset over the size on disk "
			  << 0.5 * uncompressed / compressed << ")\n";
	EXPECT_NEAR(r.progress(), 0.5, 0.1);
	while (r.next(item)) {}
	EXPECT_DOUBLE_EQ(r.progress(), 1.0);
}

TEST(RawlogReader, MissingFileIsAnErrorNamingIt)
{
	const std::string msg = inputErrorMessage([] { RawlogReader r("/nonexistent/drive.rawlog"); });
	EXPECT_NE(msg.find("/nonexistent/drive.rawlog"), std::string::npos) << msg;
	EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST(RawlogReader, TruncatedRawlogIsAnErrorAfterTheCompleteEntries)
{
	TempDir dir;
	const std::string full = dir.file("full.rawlog");
	decompress(mrptDataset(kSensoryFrameRawlog), full);
	const std::string bytes = readFile(full);
	const std::string cut = dir.file("cut.rawlog");
	writeFile(cut, bytes.substr(0, bytes.size() / 2));

	RawlogReader r(cut);
	RawlogItem it;
	size_t read = 0;
	const std::string msg = inputErrorMessage([&] {
		while (r.next(it)) read++;
	});
	EXPECT_GT(read, 100u) << "entries before the cut are delivered";
	EXPECT_NE(msg.find(cut), std::string::npos) << msg;
	EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
	EXPECT_NE(msg.find("entry"), std::string::npos) << msg;
	EXPECT_EQ(msg.find("===="), std::string::npos) << "no MRPT banner: " << msg;
	EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

// A recording cut part way, plain or gz-compressed, ends at its last whole
// record and says where it broke; a record that cannot be decoded with data
// after it is reported as corrupt.
TEST(RawlogReader, ABrokenRawlogEndsBeforeTheBreakAndReportsIt)
{
	TempDir dir;
	const std::string plain = dir.file("full.rawlog");
	decompress(mrptDataset(kSensoryFrameRawlog), plain);
	const std::string bytes = readFile(plain), gz = readFile(mrptDataset(kSensoryFrameRawlog));
	const size_t whole = readAll(plain).back().entry_index + 1;
	struct Case
	{
		std::string name, content;
		RawlogBreakKind kind;
	};
	const std::vector<Case> cases = {
		{"cut.rawlog", bytes.substr(0, bytes.size() / 2), RawlogBreakKind::Cut},
		{"cut_gz.rawlog", gz.substr(0, gz.size() / 2), RawlogBreakKind::Cut},
		{"corrupt.rawlog", bytes.substr(0, bytes.size() / 2) + std::string(4096, '\0') + bytes.substr(bytes.size() / 2),
		 RawlogBreakKind::Corrupt},
	};
	for (const auto& c : cases)
	{
		SCOPED_TRACE(c.name);
		writeFile(dir.file(c.name), c.content);
		RawlogReader r(dir.file(c.name), OnRawlogBreak::EndThere);
		RawlogItem it;
		size_t last_entry = 0, items = 0;
		while (r.next(it)) last_entry = it.entry_index, items++;
		EXPECT_FALSE(r.next(it)) << "stays at its end";
		ASSERT_TRUE(r.brokenAt().has_value());
		const RawlogBreak& b = *r.brokenAt();
		EXPECT_EQ(b.kind, c.kind) << b.describe();
		EXPECT_GT(items, 100u);
		EXPECT_LT(b.entry, whole);
		EXPECT_GE(b.entry, last_entry + 1) << "every record before the break delivered";
		EXPECT_LE(b.entry, last_entry + 2) << "(records without sensor data are not items)";
		EXPECT_GT(b.byte, 0u);
		EXPECT_LT(b.byte, bytes.size());
		EXPECT_FALSE(b.reason.empty());
		EXPECT_EQ(b.reason.find("===="), std::string::npos) << b.reason;
		EXPECT_NE(b.describe().find(std::to_string(b.byte)), std::string::npos) << b.describe();
	}
	RawlogReader complete(plain, OnRawlogBreak::EndThere);
	RawlogItem it;
	while (complete.next(it)) {}
	EXPECT_FALSE(complete.brokenAt().has_value()) << "a whole rawlog has no break";
	EXPECT_EQ(exceptionReason("==== MRPT exception ====\nMessage:  it broke \nLocation: x.h:1\n"), "it broke");
	EXPECT_EQ(exceptionReason("plain message\nsecond line"), "plain message");
}

// MRPT can store colour images inside records as JPEG (older MRPT did by
// default; 2.5 does when asked) and decodes them with libjpeg's default
// error handler, which ends the process on a fatal error
// (io/JpegErrors.cpp makes it throw). A damaged image in the second of
// three records is a corrupt record there, not the end of the program.
TEST(RawlogReader, ACorruptEmbeddedJpegImageIsACorruptRecordNotTheEndOfTheProgram)
{
	TempDir dir;
	const std::string path = dir.file("stereo.rawlog");
	{
		const bool raw_images = mrpt::img::CImage::DISABLE_JPEG_COMPRESSION();
		mrpt::img::CImage::DISABLE_JPEG_COMPRESSION(false);
		mrpt::io::CFileOutputStream out(path);
		auto ar = mrpt::serialization::archiveFrom(out);
		for (int i = 0; i < 3; i++)
		{
			mrpt::obs::CObservationStereoImages obs;
			obs.sensorLabel = "STEREO";
			for (auto* img : {&obs.imageLeft, &obs.imageRight})
			{
				img->resize(64, 48, mrpt::img::CH_RGB);
				img->filledRectangle(0, 0, 63, 47, mrpt::img::TColor(40 * i, 90, 200));
				img->filledRectangle(10, 10, 30, 30, mrpt::img::TColor(250, 20, 20));
			}
			obs.hasImageRight = true;
			ar << obs;
		}
		mrpt::img::CImage::DISABLE_JPEG_COMPRESSION(raw_images);
	}
	std::string bytes = readFile(path);
	// JPEG's start-of-image and the marker after it (FF D8 FF): the second
	// record's left image. Scrambling its header is a fatal libjpeg error.
	const std::string soi = "\xFF\xD8\xFF";
	size_t at = bytes.find(soi);
	at = bytes.find(soi, at + 1);
	at = bytes.find(soi, at + 1);
	ASSERT_NE(at, std::string::npos) << "the images are stored as JPEG";
	for (size_t i = at + 2; i < at + 40; i++) bytes[i] = char(bytes[i] ^ 0x5a);
	writeFile(path, bytes);

	RawlogReader r(path, OnRawlogBreak::EndThere);
	RawlogItem it;
	size_t items = 0;
	while (r.next(it)) items++;
	EXPECT_EQ(items, 1u) << "the first record, whole";
	ASSERT_TRUE(r.brokenAt().has_value());
	EXPECT_EQ(r.brokenAt()->kind, RawlogBreakKind::Corrupt);
	EXPECT_EQ(r.brokenAt()->entry, 1u);
	EXPECT_NE(r.brokenAt()->reason.find("CObservationStereoImages"), std::string::npos) << r.brokenAt()->reason;
	EXPECT_NE(inputErrorMessage([&] {
				  RawlogReader strict(path);
				  while (strict.next(it)) {}
			  }).find(path),
			  std::string::npos);
}

TEST(RawlogReader, FilesThatAreNotRawlogsAreErrors)
{
	TempDir dir;
	writeFile(dir.file("text.rawlog"), "this is a text file, not a rawlog\n");
	writeFile(dir.file("empty.rawlog"), "");
	auto drain = [](const std::string& p) {
		RawlogReader r(p);
		RawlogItem it;
		while (r.next(it)) {}
	};
	EXPECT_NE(inputErrorMessage([&] { drain(dir.file("text.rawlog")); }).find("not an MRPT rawlog"), std::string::npos);
	EXPECT_NE(inputErrorMessage([&] { drain(dir.file("empty.rawlog")); }).find("empty"), std::string::npos);
	EXPECT_NE(inputErrorMessage([&] { drain(dir.path()); }).find("directory"), std::string::npos);
}

TEST(RawlogReader, ReadingNeverModifiesTheInput)
{
	TempDir dir;
	const std::string copy = dir.file("drive.rawlog");
	std::filesystem::copy_file(mrptDataset("rot_scan_velodyne.rawlog"), copy);
	const std::string before = readFile(copy);
	const auto t_before = std::filesystem::last_write_time(copy);
	readAll(copy);
	EXPECT_EQ(readFile(copy), before);
	EXPECT_EQ(std::filesystem::last_write_time(copy), t_before);
}

TEST(RawlogWriter, AnUnclosedWriterLeavesNoRawlogBehind)
{
	TempDir dir;
	const std::string path = dir.file("partial.rawlog");
	{
		RawlogWriter w(path);
		const auto items = readAll(mrptDataset("test_velodyne_VLP16.rawlog"));
		w.write(*items[0].observation);
		// destroyed without close(): an interrupted import
	}
	EXPECT_FALSE(std::filesystem::exists(path));
	EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
	EXPECT_EQ(imagesDirectoryFor("/a/b/drive.rawlog"), "/a/b/drive_Images");
	EXPECT_EQ(rawlogStem("/a/b/drive.rawlog"), "/a/b/drive");
}

// A disk that fills while the last compressed block is flushed: every
// write() before close() succeeded, only gzip's final flush fails, which
// MRPT's close() does not report. The file must not be renamed into place.
TEST(RawlogWriter, AFinalFlushThatFailsIsAnErrorAndLeavesNoRawlog)
{
	TempDir dir;
	const auto items = readAll(mrptDataset("test_velodyne_VLP16.rawlog"));
	auto write = [&](const std::string& path) {
		RawlogWriter w(path);
		for (const auto& item : items)
			if (item.observation) w.write(*item.observation);
		w.close();
	};
	write(dir.file("whole.rawlog"));
	const auto whole = std::filesystem::file_size(dir.file("whole.rawlog"));
	ASSERT_GT(whole, 1000u);

	const pid_t child = ::fork();
	ASSERT_GE(child, 0);
	if (child == 0)
	{
		::signal(SIGXFSZ, SIG_IGN);
		const rlimit limit{rlim_t(whole - 100), rlim_t(whole - 100)};
		::setrlimit(RLIMIT_FSIZE, &limit);
		int code = 3;
		try
		{
			write(dir.file("cut.rawlog"));
			code = 1;  // accepted
		}
		catch (const std::exception& e)
		{
			code = std::string(e.what()).find(dir.file("cut.rawlog") + ": write failed") != std::string::npos ? 0 : 2;
		}
		::_exit(code);
	}
	int status = 0;
	ASSERT_EQ(::waitpid(child, &status, 0), child);
	ASSERT_TRUE(WIFEXITED(status));
	EXPECT_EQ(WEXITSTATUS(status), 0) << "1: a truncated rawlog accepted; 2: another message";
	EXPECT_FALSE(std::filesystem::exists(dir.file("cut.rawlog")));
	for (const auto& e : std::filesystem::directory_iterator(dir.path()))
		EXPECT_EQ(e.path().filename().string().find("cut.rawlog"), std::string::npos) << e.path();
}
