/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** The per-beam geometry of a spinning multi-beam lidar: what is needed to
 * turn a range image (rows = beams, columns = firings) back into points.
 *
 * Convention (Velodyne's): azimuth grows clockwise seen from above, so a
 * return at range d, elevation e and azimuth a lies at
 * x = d cos(e) cos(a), y = -d cos(e) sin(a), z = d sin(e). */
struct BeamTable
{
	std::string model;
	/** Elevation of each beam (row), radians, positive up. */
	std::vector<double> elevation_rad;
	/** Fixed azimuth correction of each beam, radians, subtracted from the
	 * column azimuth (Velodyne's `rotCorrection`). */
	std::vector<double> azimuth_correction_rad;
	/** When, within one column's firing period, each beam fires, as a
	 * fraction of the column spacing (VLP-16 lasers fire 2.304 us apart in a
	 * 55.296 us sequence). Zero for beams that fire together. */
	std::vector<double> firing_fraction;

	size_t beams() const { return elevation_rad.size(); }
};

/** Tables of the project's own simulated lidars ("PLACEREC_SIM32": 32 beams
 * evenly spaced from -25 to +15 degrees; "PLACEREC_SIM64": 64 beams from
 * -24.8 to +2 degrees; the simulator's "PLACEREC_SIM_HDL64E" (-24.8 to +2),
 * "PLACEREC_SIM_HDL32E" (-30.67 to +10.67) and "PLACEREC_SIM_VLP16" (-15 to
 * +15), the data-sheet fields of view of the real sensors, evenly spaced),
 * which fire all beams of a column at once. Returns
 * nullopt for any other name; the Velodyne models come from MRPT's
 * calibration files through lidarBeamTable() (LidarAdaptor.h). */
std::optional<BeamTable> simulatedBeamTable(const std::string& model);

/** A range image as a spinning lidar records it. */
struct RangeImage
{
	uint16_t rows = 0;
	uint32_t columns = 0;
	/** Row-major rows x columns, in units of `range_resolution_m`; 0 = no
	 * return. */
	std::vector<uint16_t> range;
	/** Row-major, 0-255; empty when the sensor gives none. */
	std::vector<uint8_t> intensity;
	double range_resolution_m = 0.002;
	/** Azimuth of column 0 and the sweep's total span, radians. */
	double start_azimuth_rad = 0;
	double azimuth_span_rad = 2 * 3.14159265358979323846;
};

/** Reconstructs the organised cloud of a range image with a beam table.
 * Points closer than min_range_m or farther than max_range_m are dropped;
 * ring = row and column = column of each kept point. Throws
 * std::invalid_argument when the table has fewer beams than the image rows. */
LidarCloud cloudFromRangeImage(
	const RangeImage& image, const BeamTable& beams, double min_range_m,
	double max_range_m);

}  // namespace placerec
