/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/math/TPose3D.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <placerec/core/BeamTable.h>
#include <placerec/core/LidarCloud.h>
#include <placerec/sim/RayCaster.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace placerec::sim
{
struct LidarSimOptions
{
	/** "hdl64e" (default), "hdl32e" or "vlp16". */
	std::string model = "hdl64e";
	double azimuth_resolution_deg = 0.2;
	double min_range_m = 1.0, max_range_m = 120.0;
	double range_noise_m = 0.02;
	/** Chance that a return is lost (dark or specular surfaces, etc.). */
	double dropout = 0.01;
	/** Chance that a beam passes through a tree crown. */
	double foliage_gap = 0.25;
	/** Mean depth into a crown or hedge at which a beam meets a leaf. */
	double foliage_depth_m = 0.35;
	/** The lidar's position on the vehicle: on a mast at about 2 m. */
	double mount_x_m = 0.2, mount_z_m = 2.0;
	/** The vehicle body the beams cannot pass, a box in the vehicle frame
	 * (x forward, z up from the road): by default a utility vehicle 3.0 x
	 * 1.5 m whose cab roof is 1.6 m high, 0.4 m below the lidar. */
	double body_rear_m = -1.6, body_front_m = 1.4, body_half_width_m = 0.75, body_height_m = 1.6;
	/** The time one revolution takes (10 Hz). A moving sweep's columns are
	 * fired in order over it, each from where the vehicle is then, so a
	 * sweep at 10 m/s is smeared over a metre as a real one is; 0: every
	 * column at one instant. */
	double sweep_duration_s = 0.1;
};

/** The beam table name a simulated model writes into `lidarModel`
 * ("PLACEREC_SIM_HDL64E" ...); throws std::invalid_argument for an unknown
 * model, naming the valid ones. */
std::string simulatedLidarModelName(const std::string& model);

/** One simulated sweep: the organised range image of a spinning
 * multi-beam lidar, as the reader's cloudFromRangeImage() decodes it with
 * the model's beam table, in the sensor frame (x forward, z up). Column c
 * of C was fired columnFiringOffsetS(c, C, duration_s) after the sweep's
 * middle instant, each in the sensor frame of its own instant
 * (duration 0: all at one instant). */
struct SimulatedSweep
{
	RangeImage image;
	std::string lidar_model;
	mrpt::math::TPose3D sensor_on_vehicle;
	double duration_s = 0;
};

/** The vehicle's pose `dt_s` seconds after a sweep's middle instant. */
using VehiclePoseAt = std::function<mrpt::math::TPose3D(double dt_s)>;

/** A sweep as the CObservationRotatingScan a spinning lidar records: range
 * and intensity images, the beam table's model name, the sensor pose, the
 * range limits and the sweep's duration (label and timestamp left to the
 * caller: MRPT stamps a sweep with the instant of its first column, half
 * the duration before its middle). */
mrpt::obs::CObservationRotatingScan::Ptr rotatingScanObservation(
	const SimulatedSweep& sweep, double min_range_m, double max_range_m);

class LidarSimulator
{
   public:
	LidarSimulator(const World& world, const LidarSimOptions& options);

	/** `noise_seed` decides the sweep's noise, dropouts and canopy gaps;
	 * `transients` are the things there at the sweep's time besides the
	 * world's own (SceneChanges::at). */
	SimulatedSweep sweep(const mrpt::math::TPose3D& vehicle_pose, uint64_t noise_seed,
						 const Primitives* transients = nullptr) const;

	/** A sweep fired over `duration_s` while the vehicle moves: column c
	 * from `vehicle_pose_at(columnFiringOffsetS(c, columns(), duration_s))`,
	 * the transients as they are at the middle instant. */
	SimulatedSweep sweep(const VehiclePoseAt& vehicle_pose_at, double duration_s, uint64_t noise_seed,
						 const Primitives* transients = nullptr) const;

	const BeamTable& beams() const { return m_beams; }
	uint32_t columns() const { return m_columns; }

   private:
	LidarSimOptions m_opts;
	RayCaster m_caster;
	BeamTable m_beams;
	uint32_t m_columns;
	/** Rays (row-major) that hit the vehicle's own body: never a return. */
	std::vector<bool> m_ego_blocked;
	/** Unit ray directions in the sensor frame, row-major. */
	std::vector<std::array<double, 3>> m_directions;
};

}  // namespace placerec::sim
