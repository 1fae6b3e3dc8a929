/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/FrameGroupingOptions.h>
#include <placerec/config/GpsOptions.h>
#include <placerec/config/LidarReadingOptions.h>
#include <placerec/config/StereoReadingOptions.h>
#include <placerec/core/LidarCloud.h>
#include <placerec/core/StereoPair.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogBreak.h>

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

/** How close in time an odometry pose must be to a sensor reading to place
 * it (odometry runs at tens of hertz; a reading further from it has no
 * pose). */
inline constexpr double kOdometryMaxGapS = 1.0;

/** One frame of a drive: a lidar sweep, a rectified stereo pair, or both
 * (paired by timestamp). `index` counts the frames taken (FrameSelector)
 * from 0 in time order. */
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
	/** With a bad-observation handler: observations dropped, and frames
	 * skipped because nothing was left of them. */
	size_t bad_observations = 0, skipped_frames = 0;
	/** FrameGroupingOptions::min_spacing_m / min_interval_s: frames not
	 * taken (the counts above are of frames taken), and frames taken
	 * because no odometry told their spacing. */
	size_t frames_not_taken = 0, frames_taken_without_odometry = 0;
	/** LidarReadingOptions::deskew: sweeps whose motion was taken out, and
	 * sweeps with firing times that odometry did not cover. */
	size_t sweeps_motion_compensated = 0, sweeps_motion_unknown = 0;
	/** With a broken-rawlog handler: where the rawlog broke off (the drive
	 * is the part before it). */
	std::optional<RawlogBreak> rawlog_break;
	/** With a stop condition: it held, and the drive ended before the
	 * rawlog did. */
	bool stopped = false;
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
	/** Odometry records met so far (valid during read()). */
	size_t odometryRecordsRead() const { return m_odometry_records_read; }
	/** During read(): the odometry read so far (it runs a little ahead of
	 * the frame being handed over); after it, odometry(). */
	const Trajectory& odometrySoFar() const { return m_odometry_live ? *m_odometry_live : m_odometry; }

	/** Set: a sensor observation that cannot be decoded (a missing or
	 * corrupt image, a malformed scan) is handed to `handler` and dropped
	 * from its frame, and a frame left with no sensor is skipped (frame
	 * indices stay consecutive). Unset: the InputError is thrown. */
	void onBadObservation(std::function<void(const InputError&)> handler) { m_on_bad = std::move(handler); }

	/** Set: a rawlog that breaks part way (cut, or a corrupt record) ends
	 * the drive there: every frame read before the break is handed over as
	 * at a normal end, the summary records the break, and `handler` is told
	 * of it. Unset: the InputError is thrown (after the frames read). */
	void onBrokenRawlog(std::function<void(const RawlogBreak&)> handler) { m_on_break = std::move(handler); }

	/** Asked before each rawlog record: true ends the drive there (a user's
	 * Ctrl-C), with every frame before it handed over as at a normal end,
	 * and DriveSummary::stopped set. */
	void stopWhen(std::function<bool()> requested) { m_stop = std::move(requested); }

   private:
	std::string m_path;
	DriveReaderOptions m_options;
	Trajectory m_odometry, m_gps;
	size_t m_odometry_records_read = 0;
	const Trajectory* m_odometry_live = nullptr;
	std::function<void(const InputError&)> m_on_bad;
	std::function<void(const RawlogBreak&)> m_on_break;
	std::function<bool()> m_stop;
};

}  // namespace placerec
