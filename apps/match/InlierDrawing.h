/* Multi-sensor place recognition (placerec). */
#pragma once

#include "InlierTruth.h"

#include <placerec/features/LocatedFeatures.h>

#include <string>
#include <utility>
#include <vector>

namespace cv
{
class Mat;
}

namespace placerec
{
/** The query's left image above the match's, each inlier match a line
 * between its two keypoints: white, or with the truth's classification
 * green (reprojects), orange (on the epipolar line only) and red (wrong);
 * `caption` along the top. */
void drawInliers(
	const cv::Mat& query_left, const cv::Mat& match_left, const LocatedFeatures& query, const LocatedFeatures& match,
	const std::vector<std::pair<size_t, size_t>>& pairs, const std::vector<InlierTruth>& truth,
	const std::string& caption, cv::Mat& out);

}  // namespace placerec
