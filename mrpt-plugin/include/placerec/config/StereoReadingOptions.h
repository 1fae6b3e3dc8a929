/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How stereo observations become rectified image pairs (StereoAdaptor.h). */
struct StereoReadingOptions : public OptionsBase<StereoReadingOptions>
{
	static constexpr const char* kSection = "stereo_reading";

	/** Rectify pairs whose calibration shows distortion or a rotated right
	 * camera; pairs already rectified pass through untouched. */
	bool rectify_unrectified = true;
	/** OpenCV's stereoRectify alpha: 0 keeps only valid pixels, 1 keeps all
	 * source pixels (with black borders). */
	double rectify_alpha = 0.0;
	/** Convert images to 8-bit grey (what SIFT consumes). */
	bool to_grayscale = true;

	template <class V>
	void visitFields(V& v)
	{
		v.flag(
			"rectify_unrectified", rectify_unrectified,
			"rectify pairs that are not rectified yet");
		v.real(
			"rectify_alpha", rectify_alpha, 0.0, 1.0,
			"0: crop to valid pixels, 1: keep all");
		v.flag("to_grayscale", to_grayscale, "convert to 8-bit grey");
	}
};

}  // namespace placerec
