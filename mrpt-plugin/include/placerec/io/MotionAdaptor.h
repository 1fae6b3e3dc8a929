/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/obs/CAction.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/topography/data_types.h>
#include <placerec/config/GpsOptions.h>
#include <placerec/core/Trajectory.h>

#include <optional>

namespace placerec
{
/** Builds the odometry trajectory of a drive from whichever motion records
 * the rawlog has: absolute CObservationOdometry poses, or the increments of
 * CActionRobotMovement2D/3D (actions/sensory-frames rawlogs), chained from
 * the origin. Poses are T_odom_vehicle. */
class OdometryBuilder
{
   public:
	/** Consumes an odometry observation; false for other types. */
	bool add(const mrpt::obs::CObservation& obs);
	/** Consumes a robot-movement action; false for other types. */
	bool add(const mrpt::obs::CAction& action);

	const Trajectory& trajectory() const { return m_trajectory; }

   private:
	void append(double t_s, const mrpt::poses::CPose3D& pose);
	mrpt::poses::CPose3D m_integrated;
	Trajectory m_trajectory;
};

/** Converts GPS fixes (NMEA GGA) into positions in a local
 * East-North-Up frame, x east, y north, z up, metres (WGS84 ellipsoid). The
 * origin is the first accepted fix or the one configured. */
class GpsToEnu
{
   public:
	explicit GpsToEnu(const GpsOptions& options);

	/** The ENU position of a CObservationGPS of the selected receiver
	 * carrying a GGA fix of sufficient quality; nullopt for other
	 * observations, other receivers and rejected fixes. */
	std::optional<mrpt::math::TPoint3D> enu(const mrpt::obs::CObservation& obs);

	/** The track of accepted fixes so far (orientation left at zero). */
	const Trajectory& track() const { return m_track; }
	std::optional<mrpt::topography::TGeodeticCoords> origin() const
	{
		return m_origin;
	}

   private:
	GpsOptions m_options;
	std::optional<mrpt::topography::TGeodeticCoords> m_origin;
	Trajectory m_track;
};

}  // namespace placerec
