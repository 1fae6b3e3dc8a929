/* Multi-sensor place recognition (placerec). */
// placerec-train fabmap end to end: appearance rawlogs in, a model file out
// that FAB-MAP recognises places with.
#include <gtest/gtest.h>

#include <filesystem>
#include <placerec/fabmap/FabMap.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/obs/CObservationAppearance.h>

#include "SyntheticAppearance.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
constexpr uint32_t kV = 2000;

void writeAppearances(const std::string& path, const std::vector<WordIds>& frames, const std::string& stream,
					  uint32_t vocabulary_size = kV, const std::string& vocabulary = "vocab-A")
{
	RawlogWriter w(path);
	for (size_t i = 0; i < frames.size(); i++)
	{
		CObservationAppearance a;
		a.sensorLabel = stream == "video" ? "VIDEO_BOW" : "LIDAR_BOW";
		a.timestamp = mrpt::Clock::fromDouble(1000.0 + i);
		a.stream = stream;
		a.vocabulary_id = vocabulary;
		a.vocabulary_size = vocabulary_size;
		a.word_ids = frames[i];
		w.write(a);
	}
	w.close();
}

int train(const std::string& args, std::string& out) { return runCommand(binPath("placerec-train") + " " + args, out); }
}  // namespace

TEST(TrainApp, LearnsAModelFromAppearanceRawlogs)
{
	TempDir dir;
	SyntheticScenes scenes(kV, 40, 21);
	std::vector<WordIds> a, b, lidar;
	for (int i = 0; i < 300; i++) (i % 2 ? a : b).push_back(scenes.observe(scenes.makePlace()));
	for (int i = 0; i < 50; i++) lidar.push_back(scenes.observe(scenes.makePlace()));
	writeAppearances(dir.file("a.rawlog"), a, "video");
	writeAppearances(dir.file("b.rawlog"), b, "video");
	writeAppearances(dir.file("l.rawlog"), lidar, "lidar");
	writeFile(dir.file("train.ini"), "[fabmap_training]\nsubsample_every = 2\nnew_place_samples = 100\n");

	std::string out;
	ASSERT_EQ(
		train("fabmap --rawlog " + dir.file("a.rawlog") + " --rawlog " + dir.file("b.rawlog") + " --rawlog " +
				  dir.file("l.rawlog") + " --stream video --config " + dir.file("train.ini") + " --out " +
				  dir.file("video.fabmap"),
			  out),
		0)
		<< out;
	EXPECT_NE(out.find("150 training frames (of 300)"), std::string::npos) << out;

	const auto model = std::make_shared<FabMapModel>(loadFabMapModel(dir.file("video.fabmap")));
	EXPECT_EQ(model->vocabularySize(), kV);
	EXPECT_EQ(model->vocabulary_id, "vocab-A");
	EXPECT_EQ(model->new_place_samples.size(), 100u);
	EXPECT_EQ(model->tree.training_frames, 150u);

	// The model recognises a revisit.
	FabMap fm(model, FabMapOptions{}, FabMapVariant::InvertedIndex2);
	std::vector<WordIds> route;
	for (int p = 0; p < 20; p++)
	{
		route.push_back(scenes.makePlace());
		fm.addPlace(scenes.observe(route.back()));
	}
	const auto loop = fm.query(scenes.observe(route[4])).tentativeLoop(0.99);
	ASSERT_TRUE(loop);
	EXPECT_EQ(loop->place, 4u);
}

TEST(TrainApp, BadTrainingInputIsAClearError)
{
	TempDir dir;
	SyntheticScenes scenes(kV, 40, 22);
	std::vector<WordIds> frames;
	for (int i = 0; i < 10; i++) frames.push_back(scenes.observe(scenes.makePlace()));
	std::string out;

	writeAppearances(dir.file("lidar_only.rawlog"), frames, "lidar");
	EXPECT_EQ(train("fabmap --rawlog " + dir.file("lidar_only.rawlog") + " --stream video --out " + dir.file("m"), out), 1);
	EXPECT_NE(out.find("no 'video' appearance records"), std::string::npos) << out;

	auto bad = frames;
	bad[3].push_back(kV + 5);
	writeAppearances(dir.file("bad_word.rawlog"), bad, "video");
	EXPECT_EQ(train("fabmap --rawlog " + dir.file("bad_word.rawlog") + " --stream video --out " + dir.file("m"), out), 1);
	EXPECT_NE(out.find(dir.file("bad_word.rawlog") + ": entry 3"), std::string::npos) << out;
	EXPECT_NE(out.find("outside the vocabulary"), std::string::npos) << out;

	writeAppearances(dir.file("v1.rawlog"), frames, "video", kV, "vocab-A");
	writeAppearances(dir.file("v2.rawlog"), frames, "video", kV, "vocab-B");
	EXPECT_EQ(
		train("fabmap --rawlog " + dir.file("v1.rawlog") + " --rawlog " + dir.file("v2.rawlog") +
				  " --stream video --out " + dir.file("m"),
			  out),
		1);
	EXPECT_NE(out.find("differs from the training set's 'vocab-A'"), std::string::npos) << out;
	EXPECT_FALSE(std::filesystem::exists(dir.file("m"))) << "no model written on failure";

	EXPECT_EQ(train("fabmap --stream video --out x", out), 2);
	EXPECT_EQ(train("vocabulary --rawlog x", out), 2);
}
