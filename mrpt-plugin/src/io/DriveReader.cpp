/* Multi-sensor place recognition (placerec). */
#include <mrpt/obs/CObservationStereoImages.h>
#include <placerec/core/FrameGrouper.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/InputError.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/MotionAdaptor.h>
#include <placerec/io/FrameSelector.h>
#include <placerec/io/NeighbourSweeps.h>
#include <placerec/io/SweepDeskewQueue.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/StereoAdaptor.h>

#include <map>

namespace placerec
{
void DriveReaderOptions::load(const mrpt::config::CConfigFileBase& config)
{
	grouping.load(config);
	lidar.load(config);
	stereo.load(config);
	gps.load(config);
}

namespace
{
bool labelMatches(const std::string& wanted, const std::string& label)
{
	return wanted.empty() || wanted == label;
}
}  // namespace

DriveReader::DriveReader(std::string rawlog_path, DriveReaderOptions options)
	: m_path(std::move(rawlog_path)), m_options(std::move(options))
{
}

DriveSummary DriveReader::read(
	const std::function<void(SensorFrame&)>& on_frame,
	const std::function<void(double)>& on_progress)
{
	m_odometry_records_read = 0;
	RawlogReader reader(m_path, m_on_break ? OnRawlogBreak::EndThere : OnRawlogBreak::Throw);
	FrameGrouper grouper(m_options.grouping.max_time_difference_s);
	OdometryBuilder odometry;
	m_odometry_live = &odometry.trajectory();
	struct ForgetLiveOdometry
	{
		const Trajectory*& live;
		~ForgetLiveOdometry() { live = nullptr; }
	} forget{m_odometry_live};
	GpsToEnu gps(m_options.gps);
	DriveSummary summary;
	NeighbourSweeps neighbours(m_options.lidar);
	SweepDeskewQueue deskew(m_options.lidar.deskew);
	FrameSelector selector(m_options.grouping);
	// After the local maps (a frame's neighbours are the sweeps around it,
	// taken or not): the frames the pipeline takes, numbered and counted.
	const NeighbourSweeps::Sink take = [&](SensorFrame& frame) {
		if (!selector.take(frame, odometry.trajectory()))
		{
			summary.frames_not_taken++;
			return;
		}
		frame.index = summary.frames;
		if (frame.lidar && frame.stereo) summary.frames_with_both++;
		else if (frame.lidar) summary.lidar_only_frames++;
		else summary.camera_only_frames++;
		if (summary.frames == 0) summary.first_frame_s = frame.timestamp_s;
		summary.last_frame_s = frame.timestamp_s;
		summary.frames++;
		on_frame(frame);
	};

	// Each sweep compensated for the motion during it before its local map
	// is built from it and its neighbours.
	const SweepDeskewQueue::Sink toNeighbours = [&](SensorFrame frame) {
		neighbours.push(std::move(frame), odometry.trajectory(), take);
	};
	const auto flushAll = [&] {
		deskew.flush(odometry.trajectory(), toNeighbours);
		neighbours.flush(odometry.trajectory(), take);
	};

	// What is wrong with the observation at `entry`, named as bad input.
	const auto observationError = [&](size_t entry, const mrpt::obs::CObservation& obs, const char* what) {
		return InputError(m_path, "entry " + std::to_string(entry) + " ('" + obs.sensorLabel + "'): " + what);
	};

	// Observations waiting for the grouper to settle their frame.
	std::map<size_t, std::pair<mrpt::obs::CObservation::Ptr, size_t>> pending;
	size_t next_id = 0;

	auto emit = [&](const std::vector<FrameSlots>& slots) {
		for (const auto& s : slots)
		{
			SensorFrame frame;
			frame.timestamp_s = s.timestamp_s;
			if (s.lidar)
			{
				auto [obs, entry] = pending.at(*s.lidar);
				pending.erase(*s.lidar);
				try
				{
					try
					{
						frame.lidar = lidarCloudFromObservation(*obs, m_options.lidar);
					}
					catch (const InputError&)
					{
						throw;
					}
					catch (const std::exception& e)
					{
						throw observationError(entry, *obs, e.what());
					}
				}
				catch (const InputError& e)
				{
					if (!m_on_bad) throw;
					summary.bad_observations++;
					m_on_bad(e);
				}
			}
			if (s.camera)
			{
				auto [obs, entry] = pending.at(*s.camera);
				pending.erase(*s.camera);
				const auto& st =
					dynamic_cast<const mrpt::obs::CObservationStereoImages&>(*obs);
				try
				{
					frame.stereo = stereoPairFromObservation(
						st, m_options.stereo, m_path + " (entry " + std::to_string(entry) + ")");
				}
				catch (const InputError& e)
				{
					if (!m_on_bad) throw;
					summary.bad_observations++;
					m_on_bad(e);
				}
			}
			if (!frame.lidar && !frame.stereo)
			{
				summary.skipped_frames++;
				continue;
			}
			deskew.push(std::move(frame), odometry.trajectory(), toNeighbours);
		}
	};

	RawlogItem item;
	try
	{
		while (reader.next(item))
		{
			if (m_stop && m_stop())
			{
				summary.stopped = true;
				break;
			}
			if (item.action)
			{
				if (odometry.add(*item.action))
				{
					m_odometry_records_read = ++summary.odometry_records;
					deskew.odometryGrew(odometry.trajectory(), toNeighbours);
				}
				else summary.ignored_records++;
				continue;
			}
			const auto& obs = *item.observation;
			double t = mrpt::Clock::toDouble(obs.timestamp);
			if (isLidarObservation(obs) &&
				labelMatches(m_options.grouping.lidar_sensor_label, obs.sensorLabel))
			{
				summary.lidar_observations++;
				try
				{
					t = lidarObservationTime(obs);
				}
				catch (const std::exception& e)
				{
					const InputError bad = observationError(item.entry_index, obs, e.what());
					if (!m_on_bad) throw bad;
					summary.bad_observations++;
					m_on_bad(bad);
					continue;
				}
				pending[next_id] = {item.observation, item.entry_index};
				emit(grouper.push(SensorKind::Lidar, t, next_id++));
			}
			else if (
				dynamic_cast<const mrpt::obs::CObservationStereoImages*>(&obs) &&
				labelMatches(m_options.grouping.camera_sensor_label, obs.sensorLabel))
			{
				summary.stereo_observations++;
				pending[next_id] = {item.observation, item.entry_index};
				emit(grouper.push(SensorKind::Camera, t, next_id++));
			}
			else if (odometry.add(obs))
			{
				m_odometry_records_read = ++summary.odometry_records;
				deskew.odometryGrew(odometry.trajectory(), toNeighbours);
			}
			else if (gps.enu(obs))
				summary.gps_fixes++;
			else
				summary.ignored_records++;
			if (on_progress) on_progress(reader.progress());
		}
	}
	catch (const InputError&)
	{
		// A drive cut by a bad entry still hands on the frames read before
		// it that were waiting for their odometry or neighbour sweeps.
		flushAll();
		throw;
	}
	emit(grouper.flush());
	flushAll();
	if (reader.brokenAt())
	{
		summary.rawlog_break = reader.brokenAt();
		m_on_break(*summary.rawlog_break);
	}
	summary.frames_taken_without_odometry = selector.takenWithoutOdometry();
	summary.sweeps_motion_compensated = deskew.compensated();
	summary.sweeps_motion_unknown = deskew.motionUnknown();
	if (on_progress) on_progress(1.0);
	m_odometry = odometry.trajectory();
	m_gps = gps.track();
	return summary;
}

}  // namespace placerec
