/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <Eigen/StdVector>

#include <cstdint>
#include <optional>
#include <vector>

namespace placerec
{
/** A rectified pinhole camera on the vehicle: intrinsics (pixels) and the
 * camera's pose in the vehicle frame (z forward, x right, y down). */
struct PinholeCamera
{
	double fx = 0, fy = 0, cx = 0, cy = 0;
	Eigen::Matrix4d T_vehicle_camera = Eigen::Matrix4d::Identity();
	/** A feature's position error in the image (pixels, one sigma). */
	double pixel_sigma_px = 0.5;
};

/** A frame's features as verification needs them: one descriptor per row
 * and the feature's 3-D position in the vehicle frame (stereo-triangulated
 * SIFT, or a VD-LSD salient point). */
struct LocatedFeatures
{
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> descriptors;
	/** A second descriptor of the same features, one row each, or empty.
	 * Lidar points: VD-LSD's finer verification descriptor
	 * (VdLsdOptions::verification_properties). Putative matches are those of
	 * either descriptor (matchDescriptors): each finds true partners the
	 * other misses. */
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> second_descriptors;
	std::vector<Eigen::Vector3f> positions;
	/** Each position's covariance (m^2, vehicle frame), or empty when the
	 * positions are good to [verification] inlier_threshold_m everywhere
	 * (lidar points). Stereo points have one: their depth error grows with
	 * the square of the depth. */
	std::vector<Eigen::Matrix3f, Eigen::aligned_allocator<Eigen::Matrix3f>> covariances;
	/** Stereo features: where each was seen in the camera's (left, rectified)
	 * image, and that camera; empty for lidar points. A feature's pixel is
	 * known far better than its triangulated depth: verification projects
	 * the other frame's points into this image (2D-3D). */
	std::vector<Eigen::Vector2f> pixels;
	std::optional<PinholeCamera> camera;
	/** Stereo features: the image's other keypoints, those without a usable
	 * stereo depth (no match in the right image, or too far to triangulate):
	 * where each was seen and its descriptor. Guided matching
	 * (src/verify/MatchesAtPose.h) looks among them for the other frame's
	 * points too: a far feature's pixel is known though its depth is not,
	 * and a pixel is all the 2D-3D verification needs of the query's side.
	 * SIFT's descriptor values are whole numbers 0 - 255: kept as bytes. */
	std::vector<Eigen::Vector2f> image_only_pixels;
	Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> image_only_descriptors;

	/** The located features (positions, covariances, pixels). */
	size_t size() const { return positions.size(); }
	/** Located and image-only keypoints: verification's query indices
	 * below size() are located ones, the rest image-only ones. */
	size_t keypointCount() const { return positions.size() + image_only_pixels.size(); }
	const Eigen::Vector2f& keypointPixel(size_t i) const
	{
		return i < positions.size() ? pixels[i] : image_only_pixels[i - positions.size()];
	}
};

}  // namespace placerec
