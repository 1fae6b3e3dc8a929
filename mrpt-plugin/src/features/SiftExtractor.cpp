/* Multi-sensor place recognition (placerec). */
#include <placerec/features/SiftExtractor.h>

#include <algorithm>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace placerec
{
namespace
{
/** Keypoints found on the image halved by area averaging, in the full
 * image's pixels: half-image pixel i covers full pixels 2i and 2i+1, whose
 * centre is 2i + 0.5. */
void toFullResolution(std::vector<cv::KeyPoint>& kps)
{
	for (auto& k : kps)
	{
		k.pt.x = 2.f * k.pt.x + 0.5f;
		k.pt.y = 2.f * k.pt.y + 0.5f;
		k.size *= 2.f;
	}
}
}  // namespace

SiftFeatures SiftExtractor::extract(const cv::Mat& image) const
{
	if (image.empty()) throw std::invalid_argument("SIFT: the image is empty");
	if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
		throw std::invalid_argument("SIFT: the image must be 8-bit grey or BGR");
	cv::Mat grey = image;
	if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
	const bool halve = m_options.skip_double_size_octave && grey.cols >= 32 && grey.rows >= 32;
	if (halve) cv::resize(grey, grey, cv::Size(grey.cols / 2, grey.rows / 2), 0, 0, cv::INTER_AREA);

	// One pass builds the scale space once; detecting and describing in two
	// calls would build it twice. Detect without a cap, drop the small
	// scales, then keep the strongest: capping first would spend the budget
	// on features thrown away.
	auto sift = cv::SIFT::create(0, 3, m_options.contrast_threshold, m_options.edge_threshold);
	std::vector<cv::KeyPoint> kps;
	cv::Mat desc;
	sift->detectAndCompute(grey, cv::noArray(), kps, desc);
	if (halve) toFullResolution(kps);

	std::vector<int> keep;
	for (int i = 0; i < int(kps.size()); i++)
		if (kps[size_t(i)].size >= float(m_options.min_size_px)) keep.push_back(i);
	std::stable_sort(keep.begin(), keep.end(),
					 [&](int a, int b) { return kps[size_t(a)].response > kps[size_t(b)].response; });
	if (keep.size() > size_t(m_options.max_features)) keep.resize(size_t(m_options.max_features));

	SiftFeatures f;
	f.keypoints.reserve(keep.size());
	f.descriptors.resize(Eigen::Index(keep.size()), 128);
	for (size_t r = 0; r < keep.size(); r++)
	{
		f.keypoints.push_back(kps[size_t(keep[r])]);
		const float* row = desc.ptr<float>(keep[r]);
		for (int c = 0; c < 128; c++) f.descriptors(Eigen::Index(r), c) = row[c];
	}
	return f;
}

}  // namespace placerec
