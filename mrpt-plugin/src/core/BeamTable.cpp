/* Multi-sensor place recognition (placerec). */
#include <placerec/core/BeamTable.h>

#include <cmath>
#include <stdexcept>

namespace placerec
{
namespace
{
BeamTable evenlySpaced(
	const std::string& model, int beams, double lowest_deg, double highest_deg)
{
	BeamTable t;
	t.model = model;
	for (int i = 0; i < beams; i++)
	{
		const double e =
			lowest_deg + (highest_deg - lowest_deg) * i / (beams - 1);
		t.elevation_rad.push_back(e * M_PI / 180.0);
	}
	t.azimuth_correction_rad.assign(beams, 0.0);
	t.firing_fraction.assign(beams, 0.0);
	return t;
}
}  // namespace

std::optional<BeamTable> simulatedBeamTable(const std::string& model)
{
	if (model == "PLACEREC_SIM32") return evenlySpaced(model, 32, -25.0, 15.0);
	if (model == "PLACEREC_SIM64") return evenlySpaced(model, 64, -24.8, 2.0);
	// The simulator's models, with the vertical field of view of the real
	// sensors' data sheets (64, 32 and 16 beams, evenly spaced).
	if (model == "PLACEREC_SIM_HDL64E") return evenlySpaced(model, 64, -24.8, 2.0);
	if (model == "PLACEREC_SIM_HDL32E") return evenlySpaced(model, 32, -30.67, 10.67);
	if (model == "PLACEREC_SIM_VLP16") return evenlySpaced(model, 16, -15.0, 15.0);
	return std::nullopt;
}

LidarCloud cloudFromRangeImage(
	const RangeImage& image, const BeamTable& beams, double min_range_m,
	double max_range_m)
{
	if (beams.beams() < image.rows)
		throw std::invalid_argument(
			"beam table '" + beams.model + "' has " +
			std::to_string(beams.beams()) + " beams but the range image has " +
			std::to_string(image.rows) + " rows");
	if (image.range.size() != size_t(image.rows) * image.columns)
		throw std::invalid_argument("range image size does not match rows x columns");

	LidarCloud cloud;
	cloud.rows = image.rows;
	cloud.columns = image.columns;
	const bool with_intensity = image.intensity.size() == image.range.size();
	const double column_step =
		image.columns > 0 ? image.azimuth_span_rad / image.columns : 0.0;

	for (uint16_t r = 0; r < image.rows; r++)
	{
		const double ce = std::cos(beams.elevation_rad[r]);
		const double se = std::sin(beams.elevation_rad[r]);
		for (uint32_t c = 0; c < image.columns; c++)
		{
			const size_t idx = size_t(r) * image.columns + c;
			const uint16_t raw = image.range[idx];
			if (raw == 0) continue;
			const double d = raw * image.range_resolution_m;
			if (d < min_range_m || d > max_range_m) continue;
			const double a = image.start_azimuth_rad +
				(c + beams.firing_fraction[r]) * column_step -
				beams.azimuth_correction_rad[r];
			const double xy = d * ce;
			cloud.points_sensor.emplace_back(
				float(xy * std::cos(a)), float(-xy * std::sin(a)), float(d * se));
			cloud.ring.push_back(r);
			cloud.column.push_back(c);
			if (with_intensity)
				cloud.intensity.push_back(image.intensity[idx] / 255.0f);
		}
	}
	return cloud;
}

}  // namespace placerec
