/* Multi-sensor place recognition (placerec). */
#pragma once
// A short simulated urban drive that closes a few loops (seed 33, 70
// frames over 400 m, the acceptance drives' sensor options), read with the
// default settings: the frames the e2e tests run the loop detector on.
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/DriveReader.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "DetectApp.h"
#include "TestData.h"

namespace placerec::test
{
struct ShortUrbanDrive
{
	LoopDetectorSettings settings;
	std::vector<SensorFrame> frames;
	/** The drive's directory (drive.rawlog, ground_truth.txt). */
	std::string dir;
};

/** Simulates the drive into `dir`/d and reads it; throws with the
 * simulator's output when it fails. */
inline ShortUrbanDrive simulateShortUrbanDrive(const TempDir& dir)
{
	ShortUrbanDrive d;
	d.dir = dir.file("d");
	std::string out;
	if (runCommand(binPath("placerec-rawlog") +
					   " simulate --profile urban --seed 33 --length 400 --max-frames 70 --rate 0.9 --speed 10"
					   " --azimuth-resolution 0.5 --image-format jpg --out " +
					   d.dir,
				   out) != 0)
		throw std::runtime_error("simulation failed: " + out);
	d.settings.load(*openAppConfig(defaultConfigPath()));
	DriveReader(d.dir + "/drive.rawlog", d.settings.reading).read([&](SensorFrame& f) { d.frames.push_back(f); });
	return d;
}
}  // namespace placerec::test
