/* Multi-sensor place recognition (placerec). */
// How much detail images hold at each scale: the mean number of SIFT
// keypoints per keypoint-size band (SiftScaleCounts) of each argument, a
// Markdown table row per argument. An argument is an image, or a folder
// whose *_left.* images (a simulated drive's drive_Images/) are averaged.
//
//   build/bin/placerec_bench_sift_scales DRIVE/drive_Images PHOTO.jpg ...
#include <placerec/features/SiftScales.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using placerec::SiftScaleCounts;

namespace
{
std::vector<fs::path> imagesOf(const fs::path& arg)
{
	if (!fs::is_directory(arg)) return {arg};
	std::vector<fs::path> out;
	for (const auto& e : fs::directory_iterator(arg))
		if (e.path().filename().string().find("_left.") != std::string::npos) out.push_back(e.path());
	std::sort(out.begin(), out.end());
	return out;
}
}  // namespace

int main(int argc, char** argv)
{
	if (argc < 2)
	{
		std::fprintf(stderr, "usage: %s IMAGE_OR_FOLDER...\n", argv[0]);
		return 2;
	}
	std::printf("| images | size | total |");
	for (size_t b = 0; b < SiftScaleCounts::kBands; b++) std::printf(" %s |", SiftScaleCounts::bandName(b));
	std::printf("\n|---|---|---|");
	for (size_t b = 0; b < SiftScaleCounts::kBands; b++) std::printf("---|");
	std::printf("\n");
	for (int a = 1; a < argc; a++)
	{
		const auto images = imagesOf(argv[a]);
		SiftScaleCounts mean;
		cv::Size size;
		for (const auto& path : images)
		{
			const cv::Mat grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
			if (grey.empty())
			{
				std::fprintf(stderr, "%s: not an image OpenCV can read\n", path.c_str());
				return 1;
			}
			size = grey.size();
			const auto c = placerec::countSiftScales(grey);
			for (size_t b = 0; b < SiftScaleCounts::kBands; b++) mean.counts[b] += c.counts[b] / double(images.size());
		}
		if (images.empty())
		{
			std::fprintf(stderr, "%s: no *_left.* images in the folder\n", argv[a]);
			return 1;
		}
		std::printf("| %s (%zu) | %dx%d | %.0f |", argv[a], images.size(), size.width, size.height, mean.total());
		for (size_t b = 0; b < SiftScaleCounts::kBands; b++) std::printf(" %.0f |", mean.counts[b]);
		std::printf("\n");
	}
	return 0;
}
