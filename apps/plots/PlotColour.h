/* Multi-sensor place recognition (placerec). */
#pragma once

#include <opencv2/core/types.hpp>

namespace placerec
{
/** Colours of the paper's figures 4 and 9 (blue: no loop, red: accepted,
 * green: rejected by verification) and of the project's other pictures, as
 * 0xRRGGBB: one set for the plots, the viewer's views and its 3-D scene. */
namespace plot_colour
{
constexpr unsigned kBlue = 0x1e5ac8, kRed = 0xdc1e1e, kGreen = 0x28a028, kOrange = 0xf08c00, kMagenta = 0xb400b4,
				   kGrey = 0x5a5a5a, kBlack = 0x000000;
/** The viewer's tracks. */
constexpr unsigned kOdometry = 0xb4b4b4, kOptimised = 0x8c50c8, kGroundTruth = 0x202020;
}  // namespace plot_colour

/** 0xRRGGBB as OpenCV's BGR scalar. */
inline cv::Scalar bgr(unsigned rgb) { return cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff); }

}  // namespace placerec
