/* Multi-sensor place recognition (placerec). */
#pragma once

#include <array>
#include <cstddef>

namespace cv
{
class Mat;
}

namespace placerec
{
/** How much detail an image holds at each scale: OpenCV SIFT's keypoints
 * (its defaults: no cap, contrast 0.04, edge 10, the doubled first octave)
 * counted by keypoint diameter. Measures the image, not the pipeline (which
 * caps and drops the smallest scales): simulated frames are compared with
 * real photographs by it. */
struct SiftScaleCounts
{
	static constexpr size_t kBands = 6;
	/** Lower edge of each band, pixels of keypoint diameter; the last band
	 * is open above. */
	static constexpr std::array<double, kBands> kBandFromPx{0, 4, 8, 16, 32, 64};

	std::array<double, kBands> counts{};

	double total() const;
	/** "4-8 px", "64+ px"... */
	static const char* bandName(size_t band);
};

/** Counts the SIFT keypoints of an 8-bit grey image by band. */
SiftScaleCounts countSiftScales(const cv::Mat& grey);

}  // namespace placerec
