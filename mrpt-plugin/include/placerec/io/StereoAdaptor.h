/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/StereoReadingOptions.h>
#include <placerec/core/StereoPair.h>

namespace mrpt::obs
{
class CObservationStereoImages;
}

namespace placerec
{
/** True when the pair needs no rectification: no lens distortion, equal
 * intrinsics and a right camera that is only translated along x. */
bool isRectifiedPair(const mrpt::obs::CObservationStereoImages& obs);

/** The rectified pair of a stereo observation. Images stored externally (the
 * rawlog's images folder) are loaded from disk; unrectified pairs are
 * rectified from their calibration with MRPT's CStereoRectifyMap when
 * `rectify_unrectified` is set.
 *
 * Throws InputError naming the image file when an image is missing or does
 * not decode, and InputError naming `source` (the rawlog) when the pair has
 * no right image, the two images differ in size, or the pair is unrectified
 * and rectification is disabled. */
StereoPair stereoPairFromObservation(
	const mrpt::obs::CObservationStereoImages& obs,
	const StereoReadingOptions& options, const std::string& source);

}  // namespace placerec
