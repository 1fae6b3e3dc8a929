/* Multi-sensor place recognition (placerec). */
#pragma once

#include <opencv2/core/mat.hpp>

namespace placerec
{
/** A grey or colour image as three-channel BGR, for drawing on in colour:
 * a grey one converted, a colour one shared (not copied). */
cv::Mat asBgr(const cv::Mat& image);

}  // namespace placerec
