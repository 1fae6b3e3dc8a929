/* Multi-sensor place recognition (placerec). */
// The same drive and configuration give byte-identical results: run after
// run, with one OpenMP thread or all of them (feature extraction and
// quantisation spread over the cores), and with the two streams on two
// threads or one after the other.
#include <gtest/gtest.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>

#include <string>
#include <vector>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
/** Every file of the run folder whose bytes describe what was found (not
 * report.json and the plot: they hold times and paths). */
const std::vector<std::string> kResults{"frames.csv", "loops.csv", "candidates.csv", "graph_odometry.graph",
										"graph_optimized.graph", "trajectory_optimized.txt"};

std::string detect(const TempDir& dir, const std::string& rawlog, const std::string& run, const std::string& env,
				   const std::string& config)
{
	std::string out;
	const int rc = runCommand(env + " " + binPath("placerec-detect") + " --rawlog " + rawlog + " --config " + config +
								  " --out " + dir.file(run) + " --quiet",
							  out);
	EXPECT_EQ(rc, 0) << out;
	return dir.file(run);
}
}  // namespace

TEST(Reproducibility, TheSameDriveGivesByteIdenticalResultsAcrossRunsAndThreads)
{
	TempDir dir;
	std::string out;
	// 45 frames of seed 27: its route drives a street again from frame 22,
	// so there are loops to agree on.
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") +
							 " simulate --profile urban --seed 27 --length 1360 --rate 0.9 --speed 10"
							 " --azimuth-resolution 0.5 --image-format jpg --max-frames 45 --out " +
							 dir.file("d"),
						 out),
			  0)
		<< out;
	const std::string rawlog = dir.file("d/drive.rawlog");
	const std::string config = defaultConfigPath();
	std::string serial_ini = readFile(config);
	const auto key = serial_ini.find("parallel_streams = true");
	ASSERT_NE(key, std::string::npos);
	serial_ini.replace(key, 23, "parallel_streams = false");
	writeFile(dir.file("serial.ini"), serial_ini);

	const std::string first = detect(dir, rawlog, "first", "", config);
	const std::string again = detect(dir, rawlog, "again", "", config);
	const std::string one_thread = detect(dir, rawlog, "one-thread", "OMP_NUM_THREADS=1", config);
	const std::string serial = detect(dir, rawlog, "serial", "", dir.file("serial.ini"));
	const std::string loops = readFile(first + "/loops.csv");
	ASSERT_NE(loops.find(",1,accepted"), std::string::npos) << "the drive has accepted loops to compare";
	for (const auto& name : kResults)
	{
		const std::string reference = readFile(first + "/" + name);
		ASSERT_FALSE(reference.empty()) << name;
		EXPECT_EQ(readFile(again + "/" + name), reference) << name << ": run after run";
		EXPECT_EQ(readFile(one_thread + "/" + name), reference) << name << ": one OpenMP thread";
		EXPECT_EQ(readFile(serial + "/" + name), reference) << name << ": the streams one after the other";
	}
}
