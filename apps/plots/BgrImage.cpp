/* Multi-sensor place recognition (placerec). */
#include "BgrImage.h"

#include <opencv2/imgproc.hpp>

namespace placerec
{
cv::Mat asBgr(const cv::Mat& image)
{
	if (image.channels() != 1) return image;
	cv::Mat bgr;
	cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
	return bgr;
}

}  // namespace placerec
