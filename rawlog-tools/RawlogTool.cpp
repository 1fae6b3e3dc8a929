/* Multi-sensor place recognition (placerec). */
#include "RawlogTool.h"

#include <placerec/app/CommandLine.h>
#include <placerec/io/InputError.h>

#include <ostream>

namespace placerec::rawlog_tool
{
namespace
{
struct Entry
{
	const char* name;
	Subcommand fn;
	const char* usage;
};

// One row per subcommand; each lives in its own file.
const Entry kSubcommands[] = {
	{"import-kitti", importKitti,
	 "--sequence DIR --out OUT.rawlog [--frames 94,95,198] "
	 "[--sensors lidar,stereo] [--poses POSES.txt] [--ground-truth GT.txt]\n"
	 "      KITTI odometry sequence (velodyne/, image_2/, image_3/, calib.txt,\n"
	 "      times.txt, poses) to a rawlog + TUM ground truth (Velodyne frame)"},
	{"import-clouds", importClouds,
	 "--out OUT.rawlog [--poses POSES.tum] [--rate HZ] [--label NAME] FILE...\n"
	 "      point-cloud files (.bin KITTI, .pcd, .ply) to a rawlog"},
	{"simulate", simulate,
	 "--profile urban|rural|lighting|kitti --seed N --out DIR [--rig reference|kitti]\n"
	 "      [--length M] [--rate HZ] [--speed MPS] [--max-frames N] [--hour H]\n"
	 "      [--hours 9,13,21] [--lidar hdl64e|hdl32e|vlp16|none]\n"
	 "      [--lidar-format rotating|pointcloud] [--azimuth-resolution DEG]\n"
	 "      [--max-range M] [--sweep-duration S] [--camera on|off] [--image-size 640x480]\n"
	 "      [--image-format png|jpg] [--static-scene] [--parking-stay S] [--traffic-headway S]\n"
	 "      [--pedestrian-headway S]\n"
	 "      a multi-sensor drive with exact ground truth: DIR/drive.rawlog (images\n"
	 "      in DIR/drive_Images), DIR/ground_truth.txt (TUM), DIR/world.json;\n"
	 "      lighting: one run per hour 09:00-21:00 in DIR/hour_HH/; kitti: the urban\n"
	 "      world seen by KITTI's HDL-64E and 1241x376 stereo pair at 10 Hz"},
	{"annotate", annotate,
	 "IN.rawlog OUT.rawlog [--model MODEL.ini] [--config FILE.ini]\n"
	 "      a copy of IN with each frame's bag of words: one CObservationAppearance\n"
	 "      per frame and stream (the model's vocabularies, default the bundled\n"
	 "      model) beside the observations it came from; rawlog-edit and\n"
	 "      RawLogViewer show them with the plugin, placerec-train fabmap and\n"
	 "      placerec-detect --fabmap-X read them"},
	{"info", info,
	 "RAWLOG\n"
	 "      what a rawlog holds: sensors, counts, rates, time span, and which\n"
	 "      records the pipeline uses"},
};

void printUsage(std::ostream& o)
{
	o << "usage: placerec-rawlog SUBCOMMAND [options]\n\nsubcommands:\n";
	for (const auto& e : kSubcommands) o << "  " << e.name << " " << e.usage << "\n";
}
}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err)
{
	if (args.empty() || args[0] == "--help" || args[0] == "-h")
	{
		printUsage(args.empty() ? err : out);
		return args.empty() ? 2 : 0;
	}
	for (const auto& e : kSubcommands)
	{
		if (args[0] != e.name) continue;
		const std::vector<std::string> rest(args.begin() + 1, args.end());
		try
		{
			return e.fn(rest, out);
		}
		catch (const UsageError& ex)
		{
			err << "placerec-rawlog " << e.name << ": " << ex.what() << "\nusage: placerec-rawlog "
				<< e.name << " " << e.usage << "\n";
			return 2;
		}
		catch (const std::exception& ex)
		{
			err << "placerec-rawlog " << e.name << ": error: " << ex.what() << "\n";
			return 1;
		}
	}
	err << "placerec-rawlog: unknown subcommand '" << args[0] << "'\n";
	printUsage(err);
	return 2;
}

}  // namespace placerec::rawlog_tool
