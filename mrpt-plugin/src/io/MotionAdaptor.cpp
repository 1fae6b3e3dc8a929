/* Multi-sensor place recognition (placerec). */
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/topography/conversions.h>
#include <placerec/io/MotionAdaptor.h>

namespace placerec
{
void OdometryBuilder::append(double t_s, const mrpt::poses::CPose3D& pose)
{
	// Rawlog-grabber threads may write a record slightly out of order; an
	// odometry sample older than the last one carries no new information.
	if (!m_trajectory.empty() && t_s < m_trajectory.poses().back().timestamp_s)
		return;
	m_trajectory.append(t_s, pose.asTPose());
}

bool OdometryBuilder::add(const mrpt::obs::CObservation& obs)
{
	const auto* o = dynamic_cast<const mrpt::obs::CObservationOdometry*>(&obs);
	if (!o) return false;
	append(mrpt::Clock::toDouble(o->timestamp), mrpt::poses::CPose3D(o->odometry));
	return true;
}

bool OdometryBuilder::add(const mrpt::obs::CAction& action)
{
	mrpt::poses::CPose3D increment;
	if (const auto* a2 =
			dynamic_cast<const mrpt::obs::CActionRobotMovement2D*>(&action);
		a2)
		increment = mrpt::poses::CPose3D(a2->poseChange->getMeanVal());
	else if (
		const auto* a3 =
			dynamic_cast<const mrpt::obs::CActionRobotMovement3D*>(&action);
		a3)
		increment = a3->poseChange.mean;
	else
		return false;
	m_integrated = m_integrated + increment;
	append(mrpt::Clock::toDouble(action.timestamp), m_integrated);
	return true;
}

GpsToEnu::GpsToEnu(const GpsOptions& options) : m_options(options)
{
	if (options.origin == "fixed")
		m_origin = mrpt::topography::TGeodeticCoords(
			options.origin_latitude_deg, options.origin_longitude_deg,
			options.origin_height_m);
}

std::optional<mrpt::math::TPoint3D> GpsToEnu::enu(const mrpt::obs::CObservation& obs)
{
	const auto* g = dynamic_cast<const mrpt::obs::CObservationGPS*>(&obs);
	if (!g || !g->hasMsgClass<mrpt::obs::gnss::Message_NMEA_GGA>())
		return std::nullopt;
	if (m_options.sensor_label.empty()) m_options.sensor_label = g->sensorLabel;
	if (g->sensorLabel != m_options.sensor_label) return std::nullopt;
	const auto& gga = g->getMsgByClass<mrpt::obs::gnss::Message_NMEA_GGA>().fields;
	if (gga.fix_quality < m_options.min_fix_quality || gga.fix_quality == 0)
		return std::nullopt;
	const mrpt::topography::TGeodeticCoords fix(
		gga.latitude_degrees, gga.longitude_degrees, gga.altitude_meters);
	if (!m_origin) m_origin = fix;
	mrpt::math::TPoint3D p;
	mrpt::topography::geodeticToENU_WGS84(fix, p, *m_origin);
	const double t = mrpt::Clock::toDouble(g->timestamp);
	if (m_track.empty() || t >= m_track.poses().back().timestamp_s)
		m_track.append(t, mrpt::math::TPose3D(p.x, p.y, p.z, 0, 0, 0));
	return p;
}

}  // namespace placerec
