/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/FrameGroupingOptions.h>
#include <placerec/config/GpsOptions.h>
#include <placerec/config/LidarReadingOptions.h>
#include <placerec/config/StereoReadingOptions.h>
#include <placerec/core/LidarCloud.h>
#include <placerec/core/StereoPair.h>
#include <placerec/core/Trajectory.h>

#include <functional>
#include <optional>
#include <string>

namespace placerec
{
/** Everything that decides how a rawlog becomes frames. */
struct DriveReaderOptions
{
	FrameGroupingOptions grouping;
	LidarReadingOptions lidar;
	StereoReadingOptions stereo;
	GpsOptions gps;

	/** Loads every part from its section of a configuration. */
	void load(const mrpt::config::CConfigFileBase& config);
};

/** One frame of a drive: a lidar sweep, a rectified stereo pair, or both
 * (paired by timestamp). `index` counts frames from 0 in time order. */
struct SensorFrame
{
	size_t index = 0;
	double timestamp_s = 0;
	std::optional<LidarCloud> lidar;
	std::optional<StereoPair> stereo;
};

/** What a rawlog held, as the pipeline sees it. */
struct DriveSummary
{
	size_t lidar_observations = 0, stereo_observations = 0;
	size_t odometry_records = 0, gps_fixes = 0, ignored_records = 0;
	size_t frames = 0, frames_with_both = 0, lidar_only_frames = 0,
		   camera_only_frames = 0;
	double first_frame_s = 0, last_frame_s = 0;
};

/** Reads a drive from a rawlog (RawlogReader): lidar and stereo
 * observations become SensorFrames, handed to the caller one at a time so a
 * long drive never sits in memory; odometry and GPS become trajectories,
 * available once read() returns (interpolate them at frame times).
 * Bad input is an InputError naming the file and the entry. */
class DriveReader
{
   public:
	DriveReader(std::string rawlog_path, DriveReaderOptions options);

	DriveSummary read(
		const std::function<void(SensorFrame&)>& on_frame,
		const std::function<void(double fraction)>& on_progress = {});

	const Trajectory& odometry() const { return m_odometry; }
	const Trajectory& gpsTrack() const { return m_gps; }

   private:
	std::string m_path;
	DriveReaderOptions m_options;
	Trajectory m_odometry, m_gps;
};

}  // namespace placerec
