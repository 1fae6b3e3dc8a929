/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace placerec
{
/** One lidar sweep in the sensor frame, the single cloud type the pipeline
 * consumes whatever the source (raw Velodyne packets, rotating scan, generic
 * point cloud, KITTI .bin, PCD, PLY).
 *
 * Frames: `points_sensor` are in the sensor frame (x forward, y left, z up,
 * metres); `sensor_pose_on_vehicle` maps them into the vehicle frame.
 *
 * Organisation: when the source has a ring/azimuth structure the cloud keeps
 * it. `ring[i]` is the beam (row) of point i and `column[i]` its firing index
 * (column); `rows` x `columns` is the grid size. Unorganised clouds have
 * empty `ring`/`column` and rows == columns == 0. */
/** Seconds from a sweep's middle instant to the firing of column `c` of
 * `columns`, the sweep lasting `sweep_duration_s` from its first column to
 * its last (MRPT's CObservationRotatingScan::sweepDuration). */
inline double columnFiringOffsetS(uint32_t c, uint32_t columns, double sweep_duration_s)
{
	if (columns < 2) return 0;
	return sweep_duration_s * (double(c) / double(columns - 1) - 0.5);
}

struct LidarCloud
{
	std::vector<Eigen::Vector3f> points_sensor;
	/** Reflectance in [0, 1]; empty when the source has none. */
	std::vector<float> intensity;
	std::vector<uint16_t> ring;
	std::vector<uint32_t> column;
	uint16_t rows = 0;
	uint32_t columns = 0;

	mrpt::math::TPose3D sensor_pose_on_vehicle;
	/** Seconds since the UNIX epoch (MRPT timestamps converted): the
	 * instant the sweep stands for, its middle when it has firing times. */
	double timestamp_s = 0;
	/** Firing times of an organised sweep: column c fired
	 * columnFiringOffsetS(c, columns, sweep_duration_s) after timestamp_s,
	 * each point in the sensor frame of its own instant (0: no firing
	 * times known, as for a point-cloud file). */
	double sweep_duration_s = 0;
	/** Whether every point has been moved into the sensor frame at
	 * timestamp_s (deskewSweep): what the vehicle moved while the sensor
	 * turned is taken out. */
	bool motion_compensated = false;
	std::string sensor_label;
	/** Lidar model name (e.g. "VLP16", "HDL64") where known, else empty. */
	std::string lidar_model;
	/** The neighbouring sweeps' points in this sweep's sensor frame, placed
	 * by odometry (LidarReadingOptions::local_map_sweeps; empty when off):
	 * with points_sensor, the local map the VD-LSD descriptors see. The
	 * scan registration uses the sweep alone. */
	std::vector<Eigen::Vector3f> neighbour_points_sensor;

	size_t size() const { return points_sensor.size(); }
	bool empty() const { return points_sensor.empty(); }
	bool isOrganised() const { return rows > 0 && ring.size() == size(); }
	bool hasIntensity() const { return intensity.size() == size(); }
	/** Organised, with firing times, and not yet motion-compensated: what
	 * deskewSweep works on. */
	bool awaitsMotionCompensation() const
	{
		return !motion_compensated && sweep_duration_s > 0 && columns >= 2 && column.size() == size();
	}

	/** Points transformed into the vehicle frame. */
	std::vector<Eigen::Vector3f> pointsInVehicleFrame() const;

	/** Reserves room for n points in every channel the cloud carries. */
	void reserve(size_t n, bool with_intensity, bool organised);
};

}  // namespace placerec
