/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/LidarReadingOptions.h>
#include <placerec/core/Trajectory.h>
#include <placerec/io/DriveReader.h>

#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <memory>
#include <optional>

namespace placerec
{
class PreparedScan;

/** Gives each lidar sweep its local map (LidarReadingOptions::local_map_*):
 * the points of the sweeps local_map_stride, 2 local_map_stride, ...
 * local_map_sweeps * local_map_stride sweeps before and after it, in its
 * own sensor frame, placed by odometry (LidarCloud::neighbour_points_sensor).
 *
 * Symmetric on purpose: a revisit driven the other way sees a sweep's
 * future as its past, so a map of past sweeps alone puts the two visits'
 * extra points on opposite sides of the place. A frame is therefore handed
 * on once the sweeps after it have been read (or the drive has ended), in
 * index order: frames without a sweep wait behind the sweep before them.
 * A neighbour without an odometry pose at its time or at the sweep's, or
 * further than local_map_max_gap_s in time, is left out; with local_map_icp
 * the odometry placement is the start of an ICP of the neighbour's sweep to
 * the sweep's (voxel-thinned), and a neighbour that does not align is left
 * out too. Each pair of sweeps is aligned once: the later sweep places the
 * earlier one by the inverse of the placement the earlier one found for it
 * (or leaves it out where that failed), which halves the ICPs and keeps
 * the two maps consistent. */
class NeighbourSweeps
{
   public:
	using Sink = std::function<void(SensorFrame&)>;

	explicit NeighbourSweeps(const LidarReadingOptions& options);

	/** False when local_map_sweeps is 0: push() hands every frame on at once. */
	bool enabled() const { return m_sweeps > 0; }

	/** Takes the next frame; hands on every frame now complete. `odometry`
	 * must reach the frame's time (odometry read so far). */
	void push(SensorFrame frame, const Trajectory& odometry, const Sink& sink);
	/** The drive has ended: hands on the frames still waiting, with the
	 * neighbours there are. */
	void flush(const Trajectory& odometry, const Sink& sink);

   private:
	using Cloud = std::vector<Eigen::Vector3f>;
	struct Sweep
	{
		double timestamp_s = 0;
		mrpt::math::TPose3D sensor_pose_on_vehicle;
		std::shared_ptr<const Cloud> points_sensor;
		/** Voxel-thinned, for the ICP (local_map_icp). */
		std::shared_ptr<const Cloud> thinned;
		/** Its place in the drive's order of sweeps. */
		size_t sequence = 0;
		/** Where it placed the sweeps after it (sequence, placement; none
		 * where they were left out), for their own maps. */
		std::vector<std::pair<size_t, std::optional<Eigen::Isometry3d>>> placed_ahead;
	};
	Sweep sweepOf(const LidarCloud& cloud);
	/** Lidar frames waiting after the front one. */
	size_t sweepsWaitingAfterFront() const;
	void handOnFront(const Trajectory& odometry, const Sink& sink);
	/** Where the neighbour's sensor sits in the sweep's sensor frame. */
	std::optional<Eigen::Isometry3d> placement(
		const Sweep& own, const Sweep& neighbour, const Trajectory& odometry, const PreparedScan* own_scan) const;

	size_t m_sweeps = 0, m_stride = 1;
	double m_max_gap_s = 0;
	bool m_icp = true;
	size_t m_next_sequence = 0;
	struct Waiting
	{
		SensorFrame frame;
		std::optional<Sweep> sweep;	 ///< set for a frame with a sweep
	};
	std::deque<Waiting> m_waiting;
	/** The sweeps handed on last, oldest first (the past neighbours). */
	std::deque<Sweep> m_past;
};

}  // namespace placerec
