/* Multi-sensor place recognition (placerec). */
// Rawlog records as the pipeline reads them: the input is a rawlog file
// (plain, or gz: MRPT's reader takes both) read by RawlogReader, both ways
// it can meet a break (ending the drive there, and refusing), and every
// record it yields goes through the adaptor that turns it into a frame
// part: lidar sweeps (point cloud, rotating scan, Velodyne packets), stereo
// pairs, odometry and GPS fixes. MRPT's own deserialisers run
// uninstrumented but under ASan's allocator, so their leaks and heap
// errors are found too.
//
// With PLACEREC_FUZZ_SEEDS=DIR set, the target first writes seeds to DIR:
// small rawlogs of every record type the pipeline reads, written by
// MRPT's own serialisation (share/scripts/fuzz.sh does).
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/MotionAdaptor.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/StereoAdaptor.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "FuzzFile.h"
#include "LimitedMemory.h"

// The memory a corrupt record can claim is bounded as on a small machine
// (LimitedMemory.cpp).

// MRPT leaks the message object of a GPS record that breaks off inside
// it (80 bytes a corrupt record); known, MRPT's, and harmless.
extern "C" const char* __lsan_default_suppressions() { return "leak:mrpt::obs::gnss::gnss_message::Factory\n"; }

namespace
{
using namespace placerec;
using mrpt::obs::CObservation;

CObservation::Ptr pointCloudSeed()
{
	LidarCloud cloud;
	cloud.reserve(24, true, false);
	for (int i = 0; i < 24; i++)
	{
		cloud.points_sensor.emplace_back(2.0f + 0.5f * float(i % 6), float(i / 6) - 1.5f, 0.1f * float(i % 3));
		cloud.intensity.push_back(float(i) / 24.0f);
	}
	cloud.timestamp_s = 1.0e9;
	cloud.sensor_label = "VELODYNE";
	cloud.sensor_pose_on_vehicle = mrpt::math::TPose3D(0.5, 0, 1.7, 0, 0, 0);
	return pointCloudObservation(cloud);
}

CObservation::Ptr rotatingScanSeed()
{
	auto obs = mrpt::obs::CObservationRotatingScan::Create();
	obs->sensorLabel = "VELODYNE";
	obs->timestamp = mrpt::Clock::fromDouble(1.0e9 + 0.1);
	obs->rowCount = 16;
	obs->columnCount = 12;
	obs->rangeImage.resize(16, 12);
	obs->intensityImage.resize(16, 12);
	for (int r = 0; r < 16; r++)
		for (int c = 0; c < 12; c++)
		{
			obs->rangeImage(r, c) = uint16_t(500 + 37 * r + 11 * c);
			obs->intensityImage(r, c) = uint8_t(r * 12 + c);
		}
	obs->rangeResolution = 0.01;
	obs->startAzimuth = -M_PI;
	obs->azimuthSpan = 2 * M_PI;
	obs->sweepDuration = 0.1;
	obs->lidarModel = "VLP16";
	obs->minRange = 1.0;
	obs->maxRange = 100.0;
	return obs;
}

CObservation::Ptr velodyneSeed()
{
	auto obs = mrpt::obs::CObservationVelodyneScan::Create();
	obs->sensorLabel = "VELODYNE";
	obs->timestamp = mrpt::Clock::fromDouble(1.0e9 + 0.2);
	obs->minRange = 1.0;
	obs->maxRange = 100.0;
	// Two packets of a VLP-16, as on the wire (little-endian; the fields
	// are private, the packet a packed 1206-byte record): twelve blocks of
	// an upper-bank header, the azimuth stepping 0.2 degrees a block, and
	// 32 returns at 5 m (2 mm units); then the GPS time, the strongest
	// return mode and the model byte 0x22 (VLP-16).
	using Scan = mrpt::obs::CObservationVelodyneScan;
	static_assert(sizeof(Scan::TVelodyneRawPacket) == 1206);
	obs->scan_packets.resize(2);
	uint16_t azimuth = 0;
	for (auto& packet : obs->scan_packets)
	{
		uint8_t bytes[1206] = {};
		uint8_t* b = bytes;
		const auto put16 = [&b](uint16_t v) {
			*b++ = uint8_t(v & 0xff);
			*b++ = uint8_t(v >> 8);
		};
		for (int block = 0; block < Scan::BLOCKS_PER_PACKET; block++)
		{
			put16(Scan::UPPER_BANK);
			put16(azimuth);
			azimuth = uint16_t(azimuth + 20);
			for (int r = 0; r < Scan::SCANS_PER_BLOCK; r++)
			{
				put16(2500);
				*b++ = 40;
			}
		}
		b += 4;
		*b++ = Scan::RETMODE_STRONGEST;
		*b++ = 0x22;
		std::memcpy(&packet, bytes, sizeof bytes);
	}
	return obs;
}

CObservation::Ptr stereoSeed()
{
	auto obs = mrpt::obs::CObservationStereoImages::Create();
	obs->sensorLabel = "STEREO";
	obs->timestamp = mrpt::Clock::fromDouble(1.0e9 + 0.2);
	for (auto* img : {&obs->imageLeft, &obs->imageRight})
	{
		img->resize(16, 12, mrpt::img::CH_GRAY);
		for (int y = 0; y < 12; y++)
			for (int x = 0; x < 16; x++) *img->ptr<uint8_t>(x, y) = uint8_t(x * 13 + y * 7);
	}
	obs->hasImageRight = true;
	obs->leftCamera.ncols = 16;
	obs->leftCamera.nrows = 12;
	obs->leftCamera.fx(12);
	obs->leftCamera.fy(12);
	obs->leftCamera.cx(8);
	obs->leftCamera.cy(6);
	obs->rightCamera = obs->leftCamera;
	obs->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(0.5, 0, 0, 0, 0, 0));
	return obs;
}

CObservation::Ptr odometrySeed()
{
	auto obs = mrpt::obs::CObservationOdometry::Create();
	obs->sensorLabel = "ODOMETRY";
	obs->timestamp = mrpt::Clock::fromDouble(1.0e9);
	obs->odometry = mrpt::poses::CPose2D(1.0, 0.5, 0.1);
	return obs;
}

CObservation::Ptr gpsSeed()
{
	mrpt::obs::gnss::Message_NMEA_GGA gga;
	gga.fields.UTCTime.hour = 12;
	gga.fields.latitude_degrees = 36.72;
	gga.fields.longitude_degrees = -4.42;
	gga.fields.altitude_meters = 50;
	gga.fields.fix_quality = 1;
	gga.fields.satellitesUsed = 9;
	auto obs = mrpt::obs::CObservationGPS::Create();
	obs->sensorLabel = "GPS";
	obs->timestamp = mrpt::Clock::fromDouble(1.0e9 + 0.05);
	obs->setMsg(gga);
	return obs;
}

/** A rawlog of `objects`, plain or gz. */
void writeRawlog(const std::string& path, const std::vector<const mrpt::serialization::CSerializable*>& objects,
				 bool compressed)
{
	const auto writeAll = [&](mrpt::io::CStream& out) {
		auto ar = mrpt::serialization::archiveFrom(out);
		for (const auto* o : objects) ar << *o;
	};
	if (compressed)
	{
		mrpt::io::CFileGZOutputStream out(path);
		writeAll(out);
	}
	else
	{
		mrpt::io::CFileOutputStream out(path);
		writeAll(out);
	}
}

void writeSeeds(const std::string& dir)
{
	const auto cloud = pointCloudSeed(), rotating = rotatingScanSeed(), velodyne = velodyneSeed(),
			   stereo = stereoSeed(), odometry = odometrySeed(), gps = gpsSeed();
	writeRawlog(dir + "/pointcloud.rawlog", {odometry.get(), cloud.get(), gps.get()}, false);
	writeRawlog(dir + "/rotatingscan.rawlog", {odometry.get(), rotating.get()}, false);
	writeRawlog(dir + "/velodyne.rawlog", {velodyne.get()}, false);
	writeRawlog(dir + "/stereo.rawlog", {odometry.get(), stereo.get()}, false);
	writeRawlog(dir + "/mixed.rawlog.gz", {odometry.get(), rotating.get(), stereo.get(), gps.get()}, true);
	// A sensory frame, as the actions / sensory-frames format holds its
	// observations. Its action collections are left out: MRPT's
	// CActionRobotMovement2D and CActionCollection deserialisers
	// dereference null on a corrupt field (a PDF of the wrong class, an
	// action that is not one), which this target found within minutes and
	// no reader can guard (share/doc/hardening.md). Without a seed that
	// names them, the fuzzer does not reach them.
	mrpt::obs::CSensoryFrame frame;
	frame.insert(rotating);
	frame.insert(stereo);
	writeRawlog(dir + "/sensoryframe.rawlog", {odometry.get(), &frame}, false);
}

/** Every record through its adaptor; refusals are fine. */
void adaptEverything(RawlogReader& reader)
{
	OdometryBuilder odometry;
	GpsToEnu gps{GpsOptions{}};
	const LidarReadingOptions lidar_options;
	const StereoReadingOptions stereo_options;
	RawlogItem item;
	while (reader.next(item))
	{
		if (item.action)
		{
			odometry.add(*item.action);
			continue;
		}
		const CObservation& obs = *item.observation;
		try
		{
			if (isLidarObservation(obs))
				(void)lidarCloudFromObservation(obs, lidar_options);
			else if (const auto* stereo = dynamic_cast<const mrpt::obs::CObservationStereoImages*>(&obs))
				(void)stereoPairFromObservation(*stereo, stereo_options, reader.path());
			else if (!odometry.add(obs))
				(void)gps.enu(obs);
		}
		catch (const std::exception&)
		{
		}
		(void)reader.progress();
	}
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
	if (const char* dir = std::getenv("PLACEREC_FUZZ_SEEDS")) writeSeeds(dir);
	return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	const fuzz::InputMemoryBudget budget;
	fuzz::readRefusingCleanly(data, size, "drive.rawlog", [](const std::string& path) {
		RawlogReader reader(path, OnRawlogBreak::EndThere);
		adaptEverything(reader);
		(void)reader.brokenAt();
	});
	fuzz::readRefusingCleanly(data, size, "strict.rawlog", [](const std::string& path) {
		RawlogReader reader(path, OnRawlogBreak::Throw);
		RawlogItem item;
		while (reader.next(item))
		{
		}
	});
	return 0;
}
