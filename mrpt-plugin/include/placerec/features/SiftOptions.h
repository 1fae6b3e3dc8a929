/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** SIFT on the left image and stereo correspondences for verification
 * (SiftExtractor.h, StereoMatcher.h). */
struct SiftOptions : public OptionsBase<SiftOptions>
{
	static constexpr const char* kSection = "sift";

	/** At most this many features an image (the strongest). */
	int max_features = 2000;
	/** OpenCV's default is 0.04. At 0.02 the simulated rural scenes give
	 * about twice the features, and revisits a few metres off the earlier
	 * pose keep enough inliers (share/doc/recall-at-full-precision.md,
	 * "Contrast 0.02 on pairs at their true baseline"). */
	double contrast_threshold = 0.02;
	double edge_threshold = 10.0;
	/** Features smaller than this (keypoint diameter, pixels) are ignored:
	 * the paper drops the smallest scales, which gravel on the ground gives. */
	double min_size_px = 4.0;
	/** OpenCV's SIFT always adds an octave at twice the image size; its
	 * keypoints are 1.6 to 3.2 px wide, under min_size_px, yet building it
	 * takes most of the time. When true, SIFT runs on the image halved (area
	 * average), whose double-size octave is the image's own resolution, and
	 * the keypoints are mapped back to full-image pixels. */
	bool skip_double_size_octave = true;
	/** Stereo: candidate matches on the same row (+- this many pixels) of
	 * the rectified right image, with a disparity in the range below. */
	double row_tolerance_px = 1.5;
	double min_disparity_px = 1.0;
	double max_disparity_px = 200.0;
	/** Lowe's ratio test: best / second-best descriptor distance below this. */
	double stereo_ratio = 0.8;
	/** Mutual stereo matches only: the right feature's best candidate on
	 * its own row, by the same disparity range and ratio test, must be the
	 * left feature that chose it. One-way matching lets a right feature
	 * serve several left ones, and a look-alike anywhere on the row (leaves,
	 * gravel, a cloud's edge) becomes a point at a wrong depth: against the
	 * simulator's ray-cast depths (test StereoDepthTruth) 15% of rural and
	 * 26% of urban points within 20 m were wrong one way, 5% and 12%
	 * mutual. */
	bool stereo_mutual = true;
	/** A keypoint's position error (pixels, one sigma, each axis): what a
	 * triangulated point's covariance is propagated from. */
	double keypoint_sigma_px = 0.5;
	/** Stereo points whose depth is less certain than this (one sigma,
	 * metres) are not used to verify: near the horizon a point constrains a
	 * direction only (30 m: about 89 m away at 640x480 with a 24 cm
	 * baseline, 128 m at KITTI's 1241x376 and 54 cm). The 2D-3D verification
	 * weighs each point's projection by its covariance, so a far point
	 * counts for the direction it fixes and not for the translation; the
	 * translation profile and the two-way check keep a loop that far points
	 * alone support from being accepted. At 10 m, rural revisits lost half
	 * their points to this gate and a third of their loops to "too few
	 * inliers" (share/doc/recall-at-full-precision.md). */
	double max_depth_sigma_m = 30.0;

	template <class V>
	void visitFields(V& v)
	{
		v.integer("max_features", max_features, 1, 1000000, "features an image");
		v.real("contrast_threshold", contrast_threshold, 0.0, 1.0, "OpenCV SIFT");
		v.real("edge_threshold", edge_threshold, 0.0, 1000.0, "OpenCV SIFT");
		v.real("min_size_px", min_size_px, 0.0, 1000.0, "keypoint diameter, pixels");
		v.flag("skip_double_size_octave", skip_double_size_octave, "detect on the halved image");
		v.real("row_tolerance_px", row_tolerance_px, 0.0, 50.0, "pixels");
		v.real("min_disparity_px", min_disparity_px, 0.0, 10000.0, "pixels");
		v.real("max_disparity_px", max_disparity_px, 0.0, 10000.0, "pixels");
		v.real("stereo_ratio", stereo_ratio, 0.0, 1.0, "best / second best");
		v.flag("stereo_mutual", stereo_mutual, "the right feature's best left one is the left feature");
		v.real("keypoint_sigma_px", keypoint_sigma_px, 0.0, 100.0, "pixels, one sigma");
		v.real("max_depth_sigma_m", max_depth_sigma_m, 0.0, 1e6, "metres, one sigma");
	}
};

}  // namespace placerec
