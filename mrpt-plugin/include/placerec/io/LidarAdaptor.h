/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/obs/CObservation.h>
#include <placerec/config/LidarReadingOptions.h>
#include <placerec/core/BeamTable.h>
#include <placerec/core/LidarCloud.h>

#include <optional>
#include <string>

namespace mrpt::obs
{
struct VelodyneCalibration;
}

namespace placerec
{
/** Canonical model name for the spellings MRPT uses ("VLP-16", "HDL-32E",
 * "HDL-64E", ...); names it does not know are returned unchanged. */
std::string canonicalLidarModel(const std::string& name);

/** The beam table of a lidar model: MRPT's default Velodyne calibrations
 * (VLP16, HDL32, HDL64) or the project's simulated models
 * (simulatedBeamTable()). nullopt for an unknown model, and for HDL64 on
 * MRPT 2.5.8, whose embedded HDL-64 calibration fails to parse. */
std::optional<BeamTable> lidarBeamTable(const std::string& model);

/** The beam table of a Velodyne calibration, rows in MRPT's laser order. */
BeamTable beamTableFromCalibration(
	const mrpt::obs::VelodyneCalibration& calibration, const std::string& model);

/** True for the observation types that carry lidar sweeps:
 * CObservationVelodyneScan, CObservationRotatingScan, CObservationPointCloud. */
bool isLidarObservation(const mrpt::obs::CObservation& obs);

/** The longest sweep a rotating scan may declare (a spinning lidar turns
 * at 5 - 20 Hz; a slow one still turns within a few seconds). */
constexpr double kMaxSweepDurationS = 10.0;

/** The instant a lidar observation stands for: MRPT stamps a rotating scan
 * with its first column, so a scan with a `sweepDuration` stands for its
 * middle, half the duration later; any other observation for its
 * timestamp. Throws std::runtime_error for a negative, non-finite or longer
 * than kMaxSweepDurationS sweepDuration. */
double lidarObservationTime(const mrpt::obs::CObservation& obs);

/** The cloud of a lidar observation, in the sensor frame, with its sensor
 * pose on the vehicle:
 * - CObservationVelodyneScan: raw packets decoded with MRPT's
 *   generatePointCloud() and the observation's calibration, or the default
 *   calibration of its model (from the packets' model byte, else
 *   `default_lidar_model`) when it has none; organised by laser id and
 *   azimuth bin.
 * - CObservationRotatingScan: points reconstructed from the range image and
 *   the beam table of its `lidarModel` (or `default_lidar_model`), since MRPT
 *   2.5 stores no beam angles; organised by row and column.
 * - CObservationPointCloud: its points (externally stored clouds are loaded);
 *   unorganised.
 * Returns nullopt for other observation types. Throws std::runtime_error when
 * an observation cannot be decoded (no usable calibration, etc.). */
std::optional<LidarCloud> lidarCloudFromObservation(
	const mrpt::obs::CObservation& obs, const LidarReadingOptions& options);

/** A CObservationPointCloud holding `cloud` (a CPointsMapXYZI when it has
 * intensity, else a CSimplePointsMap), with its timestamp, label and sensor
 * pose: what the importers write into rawlogs. */
mrpt::obs::CObservation::Ptr pointCloudObservation(const LidarCloud& cloud);

}  // namespace placerec
