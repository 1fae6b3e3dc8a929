/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/core/LidarCloud.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace placerec
{
/** A KITTI velodyne/NNNNNN.bin scan: little-endian float32 records x y z
 * reflectance, 16 bytes a point, in the Velodyne frame. Throws InputError when
 * the file is missing, empty, or its size is not a multiple of 16. */
LidarCloud readKittiBin(const std::string& path);

/** Writes the KITTI .bin layout (intensity 0 where the cloud has none). */
void writeKittiBin(const std::string& path, const LidarCloud& cloud);

/** A KITTI odometry sequence's calib.txt: the rectified projection matrices
 * P0..P3 (3x4) and Tr, the Velodyne-to-cam0 transform (3x4, as 4x4 here). */
struct KittiCalibration
{
	Eigen::Matrix<double, 3, 4> P[4];
	Eigen::Matrix4d T_cam0_velo = Eigen::Matrix4d::Identity();
};

/** Throws InputError when missing, or when a required key (P0..P3, Tr) is
 * absent or does not hold 12 numbers. */
KittiCalibration readKittiCalibration(const std::string& path);

/** times.txt: one timestamp (s) per frame. */
std::vector<double> readKittiTimes(const std::string& path);

/** poses/NN.txt: one 3x4 row-major pose of cam0 per frame, in the cam0 frame
 * of frame 0 (as 4x4). */
std::vector<Eigen::Matrix4d> readKittiPoses(const std::string& path);

/** The pose of the Velodyne frame of scan k in the Velodyne frame of scan 0:
 * T_w_velo_k = Tr^-1 * P_k * Tr. */
Eigen::Matrix4d kittiVelodynePose(
	const Eigen::Matrix4d& cam0_pose, const KittiCalibration& calibration);

}  // namespace placerec
