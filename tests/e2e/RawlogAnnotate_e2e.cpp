/* Multi-sensor place recognition (placerec). */
// placerec-rawlog annotate end to end: the real executable on a simulated
// drive, its records checked against the model's own words.
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/obs/CObservationAppearance.h>
#include <placerec/pipeline/ModelFiles.h>

#include <filesystem>
#include <map>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
/** An observation's identity in a rawlog: class, label, timestamp. */
std::string identity(const mrpt::obs::CObservation& o)
{
	return std::string(o.GetRuntimeClass()->className) + " " + o.sensorLabel + " " +
	       std::to_string(mrpt::Clock::toDouble(o.timestamp));
}

/** What the default model makes of every frame of `rawlog`: the words of
 * each stream, by the label and time of the observation they came from. */
std::map<std::pair<std::string, double>, WordIds> modelWords(const std::string& rawlog,
                                                             std::string& lidar_vocabulary)
{
	LoopDetectorSettings s;
	s.load(*openAppConfig(defaultConfigPath()));
	const auto models = loadModel(defaultModelPath(), s.vdlsd, s.sift, s.quantisation);
	std::map<std::pair<std::string, double>, WordIds> words;
	DriveReader(rawlog, s.reading)
	    .read(
	        [&](SensorFrame& f)
	        {
		        for (const auto& m : models)
			        if (const auto ids = m.words->appearance(f))
			        {
				        const bool lidar = m.stream() == "lidar";
				        if (lidar) lidar_vocabulary = m.words->vocabulary().id();
				        words[{lidar ? f.lidar->sensor_label : f.stereo->sensor_label,
				               lidar ? f.lidar->timestamp_s : f.stereo->timestamp_s}] = *ids;
			        }
	        });
	return words;
}

std::string simulatedDrive(const TempDir& dir, int frames)
{
	std::string out;
	EXPECT_EQ(runCommand(binPath("placerec-rawlog") +
	                         " simulate --profile urban --seed 27 --length 400 --max-frames " +
	                         std::to_string(frames) + " --rate 0.9 --speed 10 --out " + dir.file("d"),
	                     out),
	          0)
	    << out;
	return dir.file("d/drive.rawlog");
}
}  // namespace

TEST(RawlogAnnotate, EachFramesWordsSitBesideItsObservationAndNothingElseChanges)
{
	TempDir dir;
	const std::string in = simulatedDrive(dir, 16), annotated = dir.file("annotated.rawlog");
	std::string out;
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") + " annotate " + in + " " + annotated, out), 0) << out;
	EXPECT_NE(out.find("32 appearance records (lidar 16, video 16) for 16 frames"), std::string::npos) << out;

	// The copy holds the drive's observations in their order, and after
	// each sensor observation a frame used, that frame's words of it: the
	// model's words, of its vocabulary.
	std::string lidar_vocabulary;
	const auto expected = modelWords(in, lidar_vocabulary);
	std::vector<std::string> original, copied;
	{
		RawlogReader r(in);
		for (RawlogItem it; r.next(it);) original.push_back(identity(*it.observation));
	}
	RawlogReader r(annotated);
	size_t records = 0;
	std::string previous_label;
	double previous_time = -1;
	for (RawlogItem it; r.next(it);)
	{
		const auto* a = dynamic_cast<const CObservationAppearance*>(it.observation.get());
		if (!a)
		{
			copied.push_back(identity(*it.observation));
			previous_label = it.observation->sensorLabel;
			// The words are of the instant the observation stands for (a
			// rotating scan's sweep middle, the frame's instant).
			previous_time = lidarObservationTime(*it.observation);
			continue;
		}
		records++;
		EXPECT_TRUE(a->isValid());
		EXPECT_EQ(a->sensorLabel, previous_label + "_BOW");
		EXPECT_NEAR(mrpt::Clock::toDouble(a->timestamp), previous_time, 1e-6);
		const auto words = expected.find({previous_label, previous_time});
		ASSERT_NE(words, expected.end()) << previous_label;
		EXPECT_EQ(a->word_ids, words->second) << previous_label << " " << previous_time;
		if (a->stream == "lidar") EXPECT_EQ(a->vocabulary_id, lidar_vocabulary);
	}
	EXPECT_EQ(records, expected.size());
	EXPECT_EQ(copied, original);

	// Stock MRPT tools list them with the plugin.
	ASSERT_EQ(runCommand("rawlog-edit --plugins " + std::string(PLACEREC_PLUGIN_PATH) + " -i " + annotated +
	                         " --info",
	                     out),
	          0)
	    << out;
	EXPECT_NE(out.find("VELODYNE_BOW /     16 /"), std::string::npos) << out;
	EXPECT_NE(out.find("STEREO_BOW /     16 /"), std::string::npos) << out;

	// The detector reads the copy as it reads the drive (its images shared).
	for (const auto& [rawlog, run] : {std::pair{in, "r1"}, std::pair{annotated, "r2"}})
		ASSERT_EQ(runCommand(binPath("placerec-detect") + " --quiet --rawlog " + rawlog + " --ground-truth " +
		                         dir.file("d/ground_truth.txt") + " --out " + dir.file(run),
		                     out),
		          0)
		    << out;
	EXPECT_EQ(readFile(dir.file("r1/loops.csv")), readFile(dir.file("r2/loops.csv")));
	EXPECT_EQ(readFile(dir.file("r1/frames.csv")), readFile(dir.file("r2/frames.csv")));

	// FAB-MAP runs on the records alone (no features are extracted).
	ASSERT_EQ(runCommand(binPath("placerec-detect") + " --quiet --rawlog " + annotated + " --fabmap-lidar " +
	                         shareDirectory() + "/model/lidar.fabmap --out " + dir.file("r3"),
	                     out),
	          0)
	    << out;
	EXPECT_NE(
	    readFile(dir.file("r3/report.json")).find("\"stream\": \"lidar\", \"queries\": 16, \"places\": 16"),
	    std::string::npos)
	    << readFile(dir.file("r3/report.json"));

	// Refusals: a copy onto itself, a missing rawlog, a model that is not.
	EXPECT_EQ(runCommand(binPath("placerec-rawlog") + " annotate " + in + " " + in, out), 2) << out;
	EXPECT_EQ(
	    runCommand(binPath("placerec-rawlog") + " annotate " + dir.file("none.rawlog") + " x.rawlog", out),
	    1);
	EXPECT_NE(out.find(dir.file("none.rawlog")), std::string::npos) << out;
	writeFile(dir.file("bad.ini"), "[model]\nformat = 7\n");
	EXPECT_EQ(runCommand(binPath("placerec-rawlog") + " annotate " + in + " " + dir.file("x.rawlog") +
	                         " --model " + dir.file("bad.ini"),
	                     out),
	          1);
	EXPECT_NE(out.find(dir.file("bad.ini")), std::string::npos) << out;
	EXPECT_FALSE(fs::exists(dir.file("x.rawlog")));
}

TEST(RawlogAnnotate, ASensoryFrameRawlogKeepsItsFramesWithTheWordsInside)
{
	TempDir dir;
	const std::string drive = simulatedDrive(dir, 4);
	// The same drive in the actions/sensory-frames format: each observation
	// in a sensory frame of its own after an empty action collection.
	const std::string in = dir.file("sf.rawlog");
	size_t observations = 0;
	{
		RawlogWriter w(in);
		RawlogReader r(drive);
		for (RawlogItem it; r.next(it); observations++)
		{
			w.write(mrpt::obs::CActionCollection());
			mrpt::obs::CSensoryFrame sf;
			sf.insert(it.observation);
			w.write(sf);
		}
		w.close();
	}
	fs::create_directory_symlink(fs::absolute(imagesDirectoryFor(drive)), imagesDirectoryFor(in));
	std::string out;
	const std::string annotated = dir.file("annotated.rawlog");
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") + " annotate " + in + " " + annotated, out), 0) << out;
	EXPECT_NE(out.find("8 appearance records (lidar 4, video 4)"), std::string::npos) << out;

	mrpt::io::CFileGZInputStream file(annotated);
	auto archive = mrpt::serialization::archiveFrom(file);
	size_t frames = 0, action_collections = 0, with_words = 0;
	for (;;)
	{
		mrpt::serialization::CSerializable::Ptr obj;
		try
		{
			archive >> obj;
		}
		catch (const std::exception&)
		{
			break;  // the end of the file
		}
		if (std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj)) action_collections++;
		const auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj);
		if (!sf) continue;
		frames++;
		if (sf->size() == 1) continue;
		ASSERT_EQ(sf->size(), 2u);
		const auto* a = dynamic_cast<const CObservationAppearance*>(sf->getObservationByIndex(1).get());
		ASSERT_NE(a, nullptr);
		EXPECT_EQ(a->sensorLabel, sf->getObservationByIndex(0)->sensorLabel + "_BOW");
		with_words++;
	}
	EXPECT_EQ(frames, observations);
	EXPECT_EQ(action_collections, 0u) << "empty action collections carry nothing and are not copied";
	EXPECT_EQ(with_words, 8u);
}
