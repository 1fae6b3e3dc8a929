/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/Vocabulary.h>
#include <placerec/features/SiftOptions.h>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <vector>

namespace placerec
{
/** SIFT features of one image: keypoints and their 128-D descriptors. */
struct SiftFeatures
{
	std::vector<cv::KeyPoint> keypoints;
	DescriptorMatrix descriptors;  ///< one a row
	size_t size() const { return keypoints.size(); }
};

/** OpenCV 4.6's SIFT, with the smallest scales dropped (min_size_px) and
 * at most max_features kept, the strongest first. */
class SiftExtractor
{
   public:
	explicit SiftExtractor(const SiftOptions& options) : m_options(options) {}

	/** Throws std::invalid_argument for an empty image, or one that is not
	 * 8-bit grey or BGR. */
	SiftFeatures extract(const cv::Mat& image) const;

   private:
	SiftOptions m_options;
};

}  // namespace placerec
