/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

namespace placerec
{
/** Which sensor an observation came from. */
enum class SensorKind
{
	Lidar,
	Camera
};

/** A frame as indices into the caller's observation list: a lidar scan, a
 * stereo pair, or both when their timestamps are close enough. */
struct FrameSlots
{
	std::optional<size_t> lidar, camera;
	double timestamp_s = 0;	 ///< the lidar's when present, else the camera's
};

/** Pairs a time-ordered stream of lidar and camera observations into frames.
 *
 * Rule: a lidar scan and a stereo pair form one frame when they are within
 * `max_dt_s` of each other and each is the other's nearest observation of
 * the other sensor (mutual nearest neighbours); any other observation forms
 * a frame alone. An observation is settled once a later one arrives more
 * than 2 x `max_dt_s` after it, when nothing that could change its pairing
 * can still come. Frames come out in time order. Observations must arrive in non-decreasing time, except for jitter
 * below `max_dt_s` (rawlog-grabber writes sensors from separate threads). */
class FrameGrouper
{
   public:
	explicit FrameGrouper(double max_dt_s) : m_max_dt_s(max_dt_s) {}

	/** Adds observation `id`; returns the frames this settles. */
	std::vector<FrameSlots> push(SensorKind kind, double t_s, size_t id);
	/** The stream has reached `t_s` (another record of the same log, an
	 * odometry reading say): returns the frames that settles, as a sensor
	 * observation at `t_s` would. */
	std::vector<FrameSlots> advanceTo(double t_s);
	/** Settles everything still pending (end of stream). */
	std::vector<FrameSlots> flush();

   private:
	struct Pending
	{
		SensorKind kind;
		double t_s;
		size_t id;
	};
	void settleBefore(double t_s, std::vector<FrameSlots>& out, bool all);

	double m_max_dt_s;
	std::deque<Pending> m_pending;	///< sorted by time
};

}  // namespace placerec
