/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/SweepDeskew.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/DriveReader.h>

#include <deque>
#include <functional>

namespace placerec
{
/** Takes the vehicle's motion out of each sweep with firing times
 * (deskewSweep) before the frame goes on (LidarReadingOptions::deskew).
 *
 * A sweep's last columns fire after its timestamp, and in a rawlog the
 * odometry of that instant comes after the sweep; so a frame waits until the
 * odometry read reaches the end of its sweep, then is compensated and handed
 * on, frames in the order they came. A drive whose odometry stops or never
 * starts does not hold frames back: a frame with kMaxWaitingFrames frames
 * queued behind it goes on with what odometry there is (extrapolated a
 * little, else uncompensated). */
class SweepDeskewQueue
{
 public:
	using Sink = std::function<void(SensorFrame)>;
	static constexpr size_t kMaxWaitingFrames = 3;

	explicit SweepDeskewQueue(bool enabled) : m_enabled(enabled) {}

	void push(SensorFrame frame, const Trajectory& odometry, const Sink& sink);
	/** Odometry was read: hands on the frames it now covers. */
	void odometryGrew(const Trajectory& odometry, const Sink& sink);
	/** The drive ended (or broke off): hands on every frame waiting. */
	void flush(const Trajectory& odometry, const Sink& sink);

	/** Sweeps compensated, and sweeps with firing times left as they were
	 * because odometry did not cover them. */
	size_t compensated() const { return m_compensated; }
	size_t motionUnknown() const { return m_motion_unknown; }

 private:
	bool covered(const SensorFrame& frame, const Trajectory& odometry) const;
	void handOnFront(const Trajectory& odometry, const Sink& sink);
	void release(const Trajectory& odometry, const Sink& sink);

	bool m_enabled;
	std::deque<SensorFrame> m_waiting;
	size_t m_compensated = 0, m_motion_unknown = 0;
};

}  // namespace placerec
