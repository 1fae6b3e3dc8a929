/* Multi-sensor place recognition (placerec). */
#include <placerec/features/SiftScales.h>

#include <opencv2/features2d.hpp>

#include <algorithm>
#include <numeric>

namespace placerec
{
double SiftScaleCounts::total() const { return std::accumulate(counts.begin(), counts.end(), 0.0); }

const char* SiftScaleCounts::bandName(size_t band)
{
	static const char* names[kBands] = {"<4 px", "4-8 px", "8-16 px", "16-32 px", "32-64 px", "64+ px"};
	return band < kBands ? names[band] : "?";
}

SiftScaleCounts countSiftScales(const cv::Mat& grey)
{
	SiftScaleCounts out;
	std::vector<cv::KeyPoint> keypoints;
	cv::SIFT::create()->detect(grey, keypoints);
	for (const auto& k : keypoints)
	{
		const auto above = std::upper_bound(SiftScaleCounts::kBandFromPx.begin(), SiftScaleCounts::kBandFromPx.end(), double(k.size));
		out.counts[size_t(std::max<ptrdiff_t>(1, above - SiftScaleCounts::kBandFromPx.begin()) - 1)] += 1;
	}
	return out;
}

}  // namespace placerec
