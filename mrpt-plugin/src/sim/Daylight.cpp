/* Multi-sensor place recognition (placerec). */
#include <placerec/sim/Daylight.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace placerec::sim
{
namespace
{
double smoothstep(double a, double b, double x)
{
	const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
	return t * t * (3 - 2 * t);
}
Rgbf mix(const Rgbf& a, const Rgbf& b, double t)
{
	return {float(a[0] + (b[0] - a[0]) * t), float(a[1] + (b[1] - a[1]) * t), float(a[2] + (b[2] - a[2]) * t)};
}
Rgbf scale(const Rgbf& a, double s) { return {float(a[0] * s), float(a[1] * s), float(a[2] * s)}; }
}  // namespace

Daylight daylightAt(double hour)
{
	if (!(hour >= 0 && hour < 24)) throw std::invalid_argument("time of day must be within [0, 24) hours");
	Daylight d;
	d.hour = hour;
	const double day = (hour - 5.0) / 15.0;	 // 0 at sunrise, 1 at sunset
	d.sun_elevation_rad = (60.0 * M_PI / 180.0) * std::sin(M_PI * day);
	d.sun_azimuth_rad = -M_PI * day;  // east, south, west (ENU angle)
	const double ce = std::cos(d.sun_elevation_rad);
	d.to_sun = {ce * std::cos(d.sun_azimuth_rad), ce * std::sin(d.sun_azimuth_rad), std::sin(d.sun_elevation_rad)};

	const double el_deg = d.sun_elevation_rad * 180.0 / M_PI;
	// Direct light fades in over the first degrees above the horizon and
	// reddens when the sun is low; the sky light lasts into twilight.
	const double direct = 0.85 * smoothstep(-1.0, 12.0, el_deg);
	const double low = 1.0 - smoothstep(5.0, 30.0, el_deg);
	d.sun = scale(mix({1.0f, 0.97f, 0.92f}, {1.0f, 0.62f, 0.35f}, low), direct);
	const double sky = 0.004 + 0.38 * smoothstep(-12.0, 12.0, el_deg);
	d.ambient = scale(mix({0.85f, 0.9f, 1.0f}, {0.9f, 0.75f, 0.7f}, low), sky);

	const double bright = smoothstep(-13.0, 6.0, el_deg);
	const Rgbf night{0.004f, 0.005f, 0.012f};
	d.sky_horizon = mix(night, mix({0.75f, 0.82f, 0.95f}, {0.95f, 0.6f, 0.4f}, low), bright);
	d.sky_zenith = mix(night, mix({0.3f, 0.5f, 0.88f}, {0.35f, 0.4f, 0.6f}, low), bright);

	const double light = (d.ambient[0] + d.ambient[1] + d.ambient[2]) / 3 + 0.5 * (d.sun[0] + d.sun[1] + d.sun[2]) / 3;
	d.render_scale = std::clamp(0.45 / std::max(light, 1e-6), 1.0, 100.0);
	return d;
}

Daylight Daylight::scaledForRendering() const
{
	Daylight d = *this;
	auto up = [&](Rgbf& c)
	{
		for (float& v : c) v = float(std::min(1.0, v * render_scale));
	};
	up(d.sun);
	up(d.ambient);
	up(d.sky_horizon);
	up(d.sky_zenith);
	d.render_scale = 1;
	return d;
}

double autoExposure(const cv::Mat& radiance, double render_scale)
{
	CV_Assert(radiance.type() == CV_8UC3);
	const cv::Scalar mean = cv::mean(radiance);
	const double brightness = std::max(0.01, (mean[0] + mean[1] + mean[2]) / 3.0 / render_scale);
	return std::clamp(115.0 / brightness, 0.25, 32.0);
}

void recordImage(cv::Mat& image, double brightening, double render_scale, uint64_t noise_seed)
{
	CV_Assert(image.type() == CV_8UC3);
	const double exposure = std::min(brightening, 4.0);
	const double gain = std::clamp(brightening / exposure, 1.0, 8.0);

	cv::Mat signal;
	image.convertTo(signal, CV_32FC3, exposure / render_scale);  // collected light
	// Photon noise grows with the square root of the signal; read noise is
	// constant; the gain amplifies both.
	cv::RNG rng(noise_seed ? noise_seed : 1);
	cv::Mat unit(signal.size(), CV_32FC3);
	rng.fill(unit, cv::RNG::NORMAL, 0.0, 1.0);
	cv::Mat shot;
	cv::sqrt(cv::max(signal, 0.0) * 0.08, shot);
	cv::Mat read(signal.size(), CV_32FC3);
	rng.fill(read, cv::RNG::NORMAL, 0.0, 1.2);
	cv::Mat recorded = (signal + unit.mul(shot) + read) * gain;
	recorded.convertTo(image, CV_8UC3);	 // saturates at 0 and 255
}

}  // namespace placerec::sim
