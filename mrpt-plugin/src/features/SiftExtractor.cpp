/* Multi-sensor place recognition (placerec). */
#include <placerec/features/SiftExtractor.h>

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace placerec
{
SiftFeatures SiftExtractor::extract(const cv::Mat& image) const
{
	if (image.empty()) throw std::invalid_argument("SIFT: the image is empty");
	if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
		throw std::invalid_argument("SIFT: the image must be 8-bit grey or BGR");
	cv::Mat grey = image;
	if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);

	// Detect without a cap, drop the small scales, then keep the strongest:
	// capping first would spend the budget on features thrown away.
	auto sift = cv::SIFT::create(0, 3, m_options.contrast_threshold, m_options.edge_threshold);
	std::vector<cv::KeyPoint> kps;
	sift->detect(grey, kps);
	kps.erase(std::remove_if(kps.begin(), kps.end(),
							 [&](const cv::KeyPoint& k) { return k.size < float(m_options.min_size_px); }),
			  kps.end());
	std::stable_sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
		return a.response > b.response;
	});
	if (kps.size() > size_t(m_options.max_features)) kps.resize(size_t(m_options.max_features));

	SiftFeatures f;
	cv::Mat desc;
	if (!kps.empty()) sift->compute(grey, kps, desc);
	f.keypoints = kps;
	f.descriptors.resize(desc.rows, 128);
	for (int r = 0; r < desc.rows; r++)
		for (int c = 0; c < 128; c++) f.descriptors(r, c) = desc.at<float>(r, c);
	return f;
}

}  // namespace placerec
