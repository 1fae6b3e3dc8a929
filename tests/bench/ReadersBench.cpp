/* Multi-sensor place recognition (placerec). */
// How fast sensor data comes out of rawlogs and files, per scan: the readers
// must keep up with a 10 Hz lidar with room to spare for the pipeline.
#include <benchmark/benchmark.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CRawlog.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/KittiFiles.h>
#include <placerec/io/LidarAdaptor.h>

#include "TestData.h"

using namespace placerec;

namespace
{
mrpt::obs::CObservation::Ptr firstObservation(const std::string& rawlog)
{
	mrpt::obs::CRawlog r;
	r.loadFromRawLogFile(rawlog);
	return r.getAsObservation(0);
}

void decode(benchmark::State& state, const std::string& rawlog)
{
	const auto obs = firstObservation(test::mrptDataset(rawlog));
	const LidarReadingOptions opts;
	size_t points = 0;
	for (auto _ : state)
	{
		auto cloud = lidarCloudFromObservation(*obs, opts);
		points = cloud->size();
		benchmark::DoNotOptimize(cloud);
	}
	state.counters["points"] = double(points);
	state.SetItemsProcessed(state.iterations());
}
}  // namespace

// Raw VLP-16 packets through MRPT's generatePointCloud() into a LidarCloud.
static void BM_DecodeVelodyneVlp16Packets(benchmark::State& s) { decode(s, "test_velodyne_VLP16.rawlog"); }
BENCHMARK(BM_DecodeVelodyneVlp16Packets)->Unit(benchmark::kMillisecond);

// A CObservationRotatingScan rebuilt from its range image and beam table.
static void BM_RebuildRotatingScan(benchmark::State& s) { decode(s, "rot_scan_velodyne.rawlog"); }
BENCHMARK(BM_RebuildRotatingScan)->Unit(benchmark::kMillisecond);

// A KITTI HDL-64E .bin scan (121,618 points) from disk.
static void BM_ReadKittiBin(benchmark::State& state)
{
	const std::string path = test::dataPath("kitti00/velodyne/000094.bin");
	for (auto _ : state) benchmark::DoNotOptimize(readKittiBin(path));
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReadKittiBin)->Unit(benchmark::kMillisecond);

// The whole sample drive (4 HDL-64E frames, gz rawlog) through DriveReader:
// decompression, deserialisation, grouping and cloud conversion.
static void BM_ReadSampleDrivePerFrame(benchmark::State& state)
{
	const std::string rawlog = PLACEREC_SAMPLE_RAWLOG;
	size_t frames = 0;
	for (auto _ : state)
	{
		DriveReader reader(rawlog, {});
		reader.read([&](SensorFrame& f) {
			frames++;
			benchmark::DoNotOptimize(f);
		});
	}
	state.SetItemsProcessed(int64_t(frames));
}
BENCHMARK(BM_ReadSampleDrivePerFrame)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
