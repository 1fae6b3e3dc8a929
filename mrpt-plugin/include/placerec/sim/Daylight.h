/* Multi-sensor place recognition (placerec). */
#pragma once

#include <array>
#include <cstdint>

namespace cv
{
class Mat;
}

namespace placerec::sim
{
using Rgbf = std::array<float, 3>;

/** The light of one time of day over a summer prairie day: sunrise at
 * 05:00, the sun at 60 degrees about noon, sunset at 20:00, and at 21:00 the
 * sun 12 degrees below the horizon (nautical twilight: near dark).
 * The sun crosses the sky from east (+x) through south (-y) to west. */
struct Daylight
{
	double hour = 12;
	double sun_elevation_rad = 0, sun_azimuth_rad = 0;
	/** Unit vector towards the sun, world frame (z up). */
	std::array<double, 3> to_sun{0, 0, 1};
	/** Direct sunlight (colour times intensity) and sky (ambient) light. */
	Rgbf sun{1, 1, 1}, ambient{0.3f, 0.3f, 0.3f};
	/** Colour of the sky near the horizon and overhead. */
	Rgbf sky_horizon{0.7f, 0.8f, 0.95f}, sky_zenith{0.35f, 0.55f, 0.9f};
	/** How much brighter than the true light the scene is rendered (>= 1),
	 * so that a dusk scene fills the renderer's 8 bits instead of a few
	 * grey levels; the camera model divides it out (recordImage). */
	double render_scale = 1;

	/** This light times render_scale: what the renderer is given. */
	Daylight scaledForRendering() const;
};

/** Throws std::invalid_argument outside [0, 24). */
Daylight daylightAt(double hour);

/** Auto exposure: the brightening that brings the mean of a rendered
 * image (the scene's radiance times `render_scale`, 8-bit BGR) to mid grey, limited to what the
 * camera can do (4x longer exposure times 8x analogue gain). A stereo
 * camera exposes both images alike, from the left one. */
double autoExposure(const cv::Mat& radiance, double render_scale = 1);

/** The camera's response: `brightening` from autoExposure() is spent on
 * exposure time first (no extra noise) and then on analogue gain, which
 * amplifies photon (shot) noise and read noise; then 8-bit quantisation.
 * `image` (the radiance) is replaced by what the sensor records.
 * Deterministic for a given seed. */
void recordImage(cv::Mat& image, double brightening, double render_scale, uint64_t noise_seed);

}  // namespace placerec::sim
