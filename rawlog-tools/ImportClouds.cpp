/* Multi-sensor place recognition (placerec). */
// placerec-rawlog import-clouds: point-cloud files to a rawlog.
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/io/CloudFiles.h>
#include <placerec/io/InputError.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/io/TumFile.h>

#include <ostream>

#include "RawlogTool.h"

namespace placerec::rawlog_tool
{
int importClouds(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args, {"out", "poses", "rate", "label", "ground-truth"}, {});
	const std::string out_path = cl.required("out");
	const std::vector<std::string>& files = cl.positional();
	if (files.empty()) throw UsageError("no point-cloud files given");
	const double rate_hz = cl.getDouble("rate", 10.0);
	if (rate_hz <= 0) throw UsageError("--rate must be positive");

	// Poses, when given, give each file its timestamp and ground-truth pose,
	// one TUM line per file in the order the files are listed.
	Trajectory poses;
	if (cl.has("poses"))
	{
		poses = readTumTrajectory(cl.get("poses"));
		if (poses.size() != files.size())
			throw InputError(
				cl.get("poses"), "holds " + std::to_string(poses.size()) + " poses for " +
									 std::to_string(files.size()) + " point-cloud files");
	}

	RawlogWriter writer(out_path);
	size_t points = 0;
	ProgressBar progress("import-clouds");
	for (size_t i = 0; i < files.size(); i++)
	{
		LidarCloud cloud = readCloudFile(files[i]);
		cloud.timestamp_s = poses.empty() ? i / rate_hz : poses.poses()[i].timestamp_s;
		cloud.sensor_label = cl.get("label", "LIDAR");
		points += cloud.size();
		writer.write(*pointCloudObservation(cloud));
		progress.update(double(i + 1) / files.size(), files[i]);
	}
	progress.finish();
	writer.close();
	out << "wrote " << out_path << ": " << files.size() << " clouds, " << points << " points\n";
	if (!poses.empty())
	{
		const std::string gt = cl.get("ground-truth", rawlogStem(out_path) + "_ground_truth.txt");
		writeTumTrajectory(gt, poses);
		out << "wrote " << gt << ": ground truth (TUM)\n";
	}
	return 0;
}

}  // namespace placerec::rawlog_tool
