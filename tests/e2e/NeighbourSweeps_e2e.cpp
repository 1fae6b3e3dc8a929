/* Multi-sensor place recognition (placerec). */
// The lidar local map on a simulated drive: each neighbour sweep lands where
// the ground truth puts it, by ICP on sloping rural roads, where planar
// odometry cannot.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/TumFile.h>

#include <cmath>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
std::vector<SensorFrame> readDrive(const std::string& rawlog, int sweeps, bool icp, bool deskew = true)
{
	DriveReaderOptions o;
	o.lidar.local_map_sweeps = sweeps;
	o.lidar.local_map_icp = icp;
	o.lidar.deskew = deskew;
	std::vector<SensorFrame> frames;
	DriveReader(rawlog, o).read([&](SensorFrame& f) { frames.push_back(std::move(f)); });
	return frames;
}

/** RMS distance of frame i's neighbour points from where the truth puts
 * the sweeps before and after it; the points each neighbour contributed
 * in `points`. */
double neighbourErrorRms(
	const std::vector<SensorFrame>& plain, const std::vector<SensorFrame>& mapped, const Trajectory& truth, size_t i)
{
	const mrpt::poses::CPose3D sensor(plain[i].lidar->sensor_pose_on_vehicle);
	const mrpt::poses::CPose3D here = mrpt::poses::CPose3D(truth.poses()[i].pose) + sensor;
	const auto& got = mapped[i].lidar->neighbour_points_sensor;
	size_t k = 0, n = 0;
	double sum2 = 0;
	for (size_t j : {i - 1, i + 1})
	{
		const mrpt::poses::CPose3D to_here = -here + (mrpt::poses::CPose3D(truth.poses()[j].pose) + sensor);
		for (const auto& p : plain[j].lidar->points_sensor)
		{
			if (k >= got.size()) return 1e9;
			const auto& g = got[k++];
			if (!p.allFinite()) continue;
			double x, y, z;
			to_here.composePoint(p.x(), p.y(), p.z(), x, y, z);
			sum2 += (Eigen::Vector3d(x, y, z) - g.cast<double>()).squaredNorm();
			n++;
		}
	}
	if (k != got.size() || n == 0) return 1e9;
	return std::sqrt(sum2 / double(n));
}
}  // namespace

TEST(NeighbourSweeps, IcpPutsTheNeighbourSweepsWhereTheTruthDoes)
{
	TempDir tmp;
	std::string out;
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") + " simulate --profile rural --seed 23 --max-frames 8 --camera off --out " +
							 tmp.path(),
						 out),
			  0)
		<< out;
	const std::string rawlog = tmp.file("drive.rawlog");
	const Trajectory truth = readTumTrajectory(tmp.file("ground_truth.txt"));
	const auto plain = readDrive(rawlog, 0, false);
	const auto by_odometry = readDrive(rawlog, 1, false);
	const auto by_icp = readDrive(rawlog, 1, true);
	ASSERT_EQ(plain.size(), 8u);
	ASSERT_EQ(truth.size(), 8u);
	ASSERT_EQ(by_icp.size(), 8u);
	for (size_t i = 0; i < 8; i++)
	{
		ASSERT_EQ(by_icp[i].index, i) << "frames in order";
		EXPECT_EQ(by_icp[i].lidar->points_sensor, plain[i].lidar->points_sensor) << "the sweep itself untouched";
	}
	double worst_icp = 0, worst_odometry = 0;
	for (size_t i = 1; i + 1 < 8; i++)
	{
		const double icp = neighbourErrorRms(plain, by_icp, truth, i);
		const double odometry = neighbourErrorRms(plain, by_odometry, truth, i);
		worst_icp = std::max(worst_icp, icp);
		worst_odometry = std::max(worst_odometry, odometry);
	}
	EXPECT_LT(worst_icp, 0.1) << "odometry alone: " << worst_odometry;
	EXPECT_LT(worst_icp, worst_odometry);
	// The same sweeps as fired, the vehicle's motion during them left in:
	// ICP aligns smeared sweeps less well.
	const auto plain_as_fired = readDrive(rawlog, 0, false, false), icp_as_fired = readDrive(rawlog, 1, true, false);
	double worst_as_fired = 0;
	for (size_t i = 1; i + 1 < 8; i++)
		worst_as_fired = std::max(worst_as_fired, neighbourErrorRms(plain_as_fired, icp_as_fired, truth, i));
	EXPECT_LT(worst_icp, worst_as_fired);
	std::printf("neighbour points' RMS error, worst frame: ICP %.3f m (sweeps as fired %.3f m), odometry %.3f m\n",
				worst_icp, worst_as_fired, worst_odometry);
}
