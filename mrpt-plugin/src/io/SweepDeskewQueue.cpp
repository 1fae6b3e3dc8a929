/* Multi-sensor place recognition (placerec). */
#include <placerec/io/SweepDeskewQueue.h>

namespace placerec
{
bool SweepDeskewQueue::covered(const SensorFrame& frame, const Trajectory& odometry) const
{
	if (!frame.lidar || !frame.lidar->awaitsMotionCompensation()) return true;
	const double sweep_end = frame.lidar->timestamp_s + frame.lidar->sweep_duration_s / 2;
	return !odometry.empty() && odometry.poses().back().timestamp_s >= sweep_end;
}

void SweepDeskewQueue::handOnFront(const Trajectory& odometry, const Sink& sink)
{
	SensorFrame frame = std::move(m_waiting.front());
	m_waiting.pop_front();
	if (frame.lidar)
	{
		const SweepDeskew outcome = deskewSweep(*frame.lidar, odometry);
		if (outcome == SweepDeskew::Compensated)
			m_compensated++;
		else if (outcome == SweepDeskew::MotionUnknown)
			m_motion_unknown++;
	}
	sink(std::move(frame));
}

void SweepDeskewQueue::release(const Trajectory& odometry, const Sink& sink)
{
	while (!m_waiting.empty() &&
	       (covered(m_waiting.front(), odometry) || m_waiting.size() > kMaxWaitingFrames))
		handOnFront(odometry, sink);
}

void SweepDeskewQueue::push(SensorFrame frame, const Trajectory& odometry, const Sink& sink)
{
	if (!m_enabled)
	{
		sink(std::move(frame));
		return;
	}
	m_waiting.push_back(std::move(frame));
	release(odometry, sink);
}

void SweepDeskewQueue::odometryGrew(const Trajectory& odometry, const Sink& sink)
{
	if (!m_waiting.empty()) release(odometry, sink);
}

void SweepDeskewQueue::flush(const Trajectory& odometry, const Sink& sink)
{
	while (!m_waiting.empty()) handOnFront(odometry, sink);
}

}  // namespace placerec
