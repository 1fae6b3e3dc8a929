/* Multi-sensor place recognition (placerec). */
#include "InlierDrawing.h"

#include "BgrImage.h"
#include "PlotColour.h"

#include <opencv2/imgproc.hpp>

namespace placerec
{
namespace
{
cv::Scalar colourOf(InlierTruth t)
{
	switch (t)
	{
		case InlierTruth::Reprojects: return bgr(plot_colour::kGreen);
		case InlierTruth::OnEpipolarLine: return bgr(plot_colour::kOrange);
		case InlierTruth::Wrong: break;
	}
	return bgr(plot_colour::kRed);
}
}  // namespace

void drawInliers(
	const cv::Mat& query_left, const cv::Mat& match_left, const LocatedFeatures& query, const LocatedFeatures& match,
	const std::vector<std::pair<size_t, size_t>>& pairs, const std::vector<InlierTruth>& truth,
	const std::string& caption, cv::Mat& out)
{
	const cv::Mat q = asBgr(query_left), m = asBgr(match_left);
	const int header = 24, width = std::max(q.cols, m.cols);
	out = cv::Mat(header + q.rows + m.rows, width, CV_8UC3, cv::Scalar(255, 255, 255));
	q.copyTo(out(cv::Rect(0, header, q.cols, q.rows)));
	m.copyTo(out(cv::Rect(0, header + q.rows, m.cols, m.rows)));
	cv::putText(out, caption, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
	for (size_t k = 0; k < pairs.size(); k++)
	{
		const Eigen::Vector2f& a = query.keypointPixel(pairs[k].first);
		const Eigen::Vector2f& b = match.pixels[pairs[k].second];
		const cv::Point2f pa(a.x(), a.y() + float(header)), pb(b.x(), b.y() + float(header + q.rows));
		const cv::Scalar colour = k < truth.size() ? colourOf(truth[k]) : cv::Scalar(255, 255, 255);
		cv::line(out, pa, pb, colour, 1, cv::LINE_AA);
		cv::circle(out, pa, 3, colour, 1, cv::LINE_AA);
		cv::circle(out, pb, 3, colour, 1, cv::LINE_AA);
	}
}

}  // namespace placerec
