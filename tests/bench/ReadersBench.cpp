/* Multi-sensor place recognition (placerec). */
// How fast sensor data comes out of rawlogs and files, per scan: the readers
// must keep up with a 10 Hz lidar with room to spare for the pipeline.
#include <benchmark/benchmark.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CRawlog.h>
#include <placerec/core/SweepDeskew.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/KittiFiles.h>
#include <placerec/io/LidarAdaptor.h>

#include <cmath>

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

// The vehicle's motion taken out of a sweep at KITTI's size (64 rows x
// 2,000 columns, 128,000 points) by odometry at 10 Hz (deskewSweep): one
// pose interpolated and one rigid motion applied a column.
static void BM_DeskewKittiSizeSweep(benchmark::State& state)
{
	LidarCloud sweep;
	sweep.rows = 64;
	sweep.columns = 2000;
	sweep.timestamp_s = 100;
	sweep.sweep_duration_s = 0.1;
	sweep.sensor_pose_on_vehicle = {0, 0, 1.73, 0, 0, 0};
	for (uint32_t c = 0; c < sweep.columns; c++)
		for (uint16_t r = 0; r < sweep.rows; r++)
		{
			const double az = -2 * M_PI * c / sweep.columns, range = 5 + (r * 37 + c) % 60;
			sweep.points_sensor.emplace_back(float(range * std::cos(az)), float(range * std::sin(az)), -1.5f);
			sweep.ring.push_back(r);
			sweep.column.push_back(c);
		}
	Trajectory odometry;
	for (int k = 0; k <= 20; k++)
		odometry.append(99 + 0.1 * k, {10.0 * 0.1 * k, 0.02 * k, 0, 0.01 * k, 0, 0});
	for (auto _ : state)
	{
		state.PauseTiming();
		LidarCloud cloud = sweep;
		state.ResumeTiming();
		benchmark::DoNotOptimize(deskewSweep(cloud, odometry));
	}
	state.counters["points"] = double(sweep.size());
	state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DeskewKittiSizeSweep)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
