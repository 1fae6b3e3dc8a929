/* Multi-sensor place recognition (placerec). */
// placerec-train fabmap end to end: appearance rawlogs in, a model file out
// that FAB-MAP recognises places with.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <placerec/bow/Vocabulary.h>
#include <placerec/fabmap/FabMap.h>

#include <algorithm>
#include <placerec/io/LidarAdaptor.h>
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

// A training rawlog cut part way trains on the records before the cut, and
// says so.
TEST(TrainApp, ACutTrainingRawlogTrainsOnThePartBeforeTheCut)
{
	TempDir dir;
	SyntheticScenes scenes(kV, 40, 23);
	std::vector<WordIds> a, b;
	for (int i = 0; i < 300; i++) (i % 2 ? a : b).push_back(scenes.observe(scenes.makePlace()));
	writeAppearances(dir.file("a.rawlog"), a, "video");
	writeAppearances(dir.file("b.rawlog"), b, "video");
	const std::string whole = readFile(dir.file("b.rawlog"));
	writeFile(dir.file("b_cut.rawlog"), whole.substr(0, whole.size() / 2));
	writeFile(dir.file("train.ini"), "[fabmap_training]\nsubsample_every = 1\nnew_place_samples = 100\n");
	std::string out;
	ASSERT_EQ(train("fabmap --rawlog " + dir.file("a.rawlog") + " --rawlog " + dir.file("b_cut.rawlog") +
						" --stream video --config " + dir.file("train.ini") + " --out " + dir.file("video.fabmap"),
					out),
			  0)
		<< out;
	EXPECT_NE(out.find("warning: " + dir.file("b_cut.rawlog") + ": truncated rawlog: it ends inside entry"),
			  std::string::npos)
		<< out;
	EXPECT_NE(out.find("training on the part before it"), std::string::npos) << out;
	const auto model = loadFabMapModel(dir.file("video.fabmap"));
	EXPECT_GT(model.tree.training_frames, 150u + 40u) << "a's frames and the first of b's";
	EXPECT_LT(model.tree.training_frames, 300u);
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

namespace
{
/** A drive whose frames carry lidar clouds and video appearance records:
 * 30 places, then the first 20 again. Returns each frame's place. */
std::vector<int> writeDriveWithAppearances(const std::string& path, SyntheticScenes& scenes, const std::string& vocab)
{
	std::vector<WordIds> places;
	for (int p = 0; p < 30; p++) places.push_back(scenes.makePlace());
	std::vector<int> route;
	for (int p = 0; p < 30; p++) route.push_back(p);
	for (int p = 0; p < 20; p++) route.push_back(p);
	RawlogWriter w(path);
	for (size_t i = 0; i < route.size(); i++)
	{
		LidarCloud c;
		for (int k = 0; k < 10; k++) c.points_sensor.emplace_back(5.0f + k, 1.0f, 0.5f);
		c.timestamp_s = 2000.0 + 0.5 * i;
		c.sensor_label = "LIDAR";
		w.write(*pointCloudObservation(c));
		CObservationAppearance a;
		a.sensorLabel = "VIDEO_BOW";
		a.timestamp = mrpt::Clock::fromDouble(c.timestamp_s + 0.01);
		a.stream = "video";
		a.vocabulary_id = vocab;
		a.vocabulary_size = kV;
		a.word_ids = scenes.observe(places[route[i]]);
		w.write(a);
	}
	w.close();
	return route;
}
}  // namespace

TEST(DetectWithFabMap, WritesEveryCandidateAndFindsTheRevisits)
{
	TempDir dir;
	SyntheticScenes scenes(kV, 40, 23);
	std::vector<WordIds> training;
	for (int i = 0; i < 400; i++) training.push_back(scenes.observe(scenes.makePlace()));
	writeAppearances(dir.file("train.rawlog"), training, "video");
	std::string out;
	ASSERT_EQ(train("fabmap --rawlog " + dir.file("train.rawlog") + " --stream video --out " + dir.file("v.fabmap"), out), 0)
		<< out;
	const auto route = writeDriveWithAppearances(dir.file("drive.rawlog"), scenes, "vocab-A");
	// Appearance records have nothing to verify: FAB-MAP is the judge here,
	// at the paper's threshold (the default 0 leaves it to verification).
	writeFile(dir.file("paper.ini"), "[fabmap]\nloop_probability_threshold = 0.99\n");

	ASSERT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + dir.file("drive.rawlog") + " --fabmap-video " +
				dir.file("v.fabmap") + " --config " + dir.file("paper.ini") + " --out " + dir.file("run"),
			out),
		0)
		<< out;
	EXPECT_NE(out.find("FAB-MAP video      50 queries, 50 places"), std::string::npos) << out;

	// Parse candidates.csv: the tentative loops, frame -> matched frame.
	std::istringstream csv(readFile(dir.file("run/candidates.csv")));
	std::string line;
	std::getline(csv, line);
	EXPECT_EQ(line.rfind("stream,frame,timestamp_s,update,place,new_place_probability,rank,", 0), 0u) << line;
	std::map<int, int> loops;
	std::set<int> queried;
	while (std::getline(csv, line))
	{
		std::vector<std::string> f;
		std::stringstream ss(line);
		for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
		ASSERT_GE(f.size(), 11u) << line;
		queried.insert(std::stoi(f[1]));
		if (line.back() == '1' && f[6] == "1") loops[std::stoi(f[1])] = std::stoi(f[8]);  // the best hypothesis
	}
	EXPECT_EQ(queried.size(), 50u) << "every frame is queried";
	size_t right = 0;
	for (const auto& [frame, matched] : loops)
	{
		EXPECT_GE(frame, 30) << "no loop in the first traversal";
		right += route[frame] == route[matched];
	}
	EXPECT_EQ(right, loops.size()) << "every tentative loop is at the right place";
	EXPECT_GE(loops.size(), 18u) << "revisits found";
	EXPECT_NE(readFile(dir.file("run/report.json")).find("\"stream\": \"video\", \"queries\": 50"), std::string::npos);

	// A model for another vocabulary is refused, and the run folder stays.
	const std::string before = readFile(dir.file("run/candidates.csv"));
	writeDriveWithAppearances(dir.file("other.rawlog"), scenes, "vocab-B");
	EXPECT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + dir.file("other.rawlog") + " --fabmap-video " +
				dir.file("v.fabmap") + " --out " + dir.file("run"),
			out),
		1);
	EXPECT_NE(out.find("but the FAB-MAP model is for 'vocab-A'"), std::string::npos) << out;
	EXPECT_EQ(readFile(dir.file("run/candidates.csv")), before);
}

// The lidar stream from raw scans: VD-LSD words of a trained vocabulary,
// a FAB-MAP model trained on them, and placerec-detect running both. Four
// scans cannot say how well places are recognised (their own frames are
// the new-place samples); this checks the stages fit together.
TEST(LidarStream, VocabularyFabMapAndDetectFromRawScans)
{
	TempDir dir;
	const std::string sample = PLACEREC_SAMPLE_RAWLOG;
	writeFile(dir.file("t.ini"), "[vocabulary_training]\nwords = 40\n[fabmap]\nexclude_recent_places = 0\n");
	const std::string cfg = " --config " + dir.file("t.ini") + " --quiet";
	std::string out;
	ASSERT_EQ(train("vocabulary --rawlog " + sample + " --stream lidar --out " + dir.file("l.voc") + cfg, out), 0) << out;
	EXPECT_NE(out.find("lidar vocabulary of 40 words"), std::string::npos) << out;
	ASSERT_EQ(
		train("fabmap --rawlog " + sample + " --stream lidar --vocabulary " + dir.file("l.voc") + " --out " +
				  dir.file("l.fabmap") + cfg,
			  out),
		0)
		<< out;
	const FabMapModel model = loadFabMapModel(dir.file("l.fabmap"));
	EXPECT_EQ(model.vocabularySize(), 40u);
	EXPECT_EQ(model.vocabulary_id.rfind("vdlsd:", 0), 0u);

	ASSERT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + sample + " --vocabulary-lidar " + dir.file("l.voc") +
				" --fabmap-lidar " + dir.file("l.fabmap") + " --out " + dir.file("run") + cfg,
			out),
		0)
		<< out;
	EXPECT_NE(out.find("  lidar        4       4"), std::string::npos) << "4 frames, 4 places: " << out;
	const std::string csv = readFile(dir.file("run/candidates.csv"));
	for (int frame = 0; frame < 4; frame++)
		EXPECT_NE(csv.find("\nlidar," + std::to_string(frame) + ","), std::string::npos) << csv;
	// Frame 3 (KITTI 199) has the three earlier frames as candidates.
	EXPECT_NE(csv.find("\nlidar,3,20.630960,added,3,"), std::string::npos) << csv;
	EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1 + 1 + 2 + 3) << csv;

	// The tree quantiser gives the same stage (approximate words).
	writeFile(dir.file("tree.ini"), "[fabmap]\nexclude_recent_places = 0\n[quantisation]\nmethod = tree\n"
									 "tree_branching = 4\ntree_leaf_size = 8\n");
	ASSERT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + sample + " --vocabulary-lidar " + dir.file("l.voc") +
				" --fabmap-lidar " + dir.file("l.fabmap") + " --out " + dir.file("run_tree") + " --config " +
				dir.file("tree.ini") + " --quiet",
			out),
		0)
		<< out;
	EXPECT_NE(out.find("  lidar        4       4"), std::string::npos) << out;

	// A vocabulary other than the model's is refused.
	writeFile(dir.file("u.ini"), "[vocabulary_training]\nwords = 30\n");
	ASSERT_EQ(train("vocabulary --rawlog " + sample + " --stream lidar --out " + dir.file("m.voc") + " --config " +
						dir.file("u.ini") + " --quiet",
					out),
			  0);
	EXPECT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + sample + " --vocabulary-lidar " + dir.file("m.voc") +
				" --fabmap-lidar " + dir.file("l.fabmap") + " --out " + dir.file("run2") + cfg,
			out),
		1);
	EXPECT_NE(out.find("FAB-MAP model is for vocabulary 'vdlsd:"), std::string::npos) << out;

	EXPECT_EQ(train("vocabulary --rawlog " + sample + " --stream video --out " + dir.file("x.voc"), out), 1);
	EXPECT_NE(out.find("no video frames with features"), std::string::npos) << "the sample has no images: " << out;
}

// The video stream from images: SIFT words of a trained vocabulary. The
// frames are KITTI scans with real stereo pairs of mrpt-common as images.
TEST(VideoStream, VocabularyFabMapAndDetectFromImages)
{
	TempDir dir;
	std::filesystem::copy(dataPath("kitti00"), dir.file("seq"), std::filesystem::copy_options::recursive);
	std::filesystem::create_directories(dir.file("seq/image_2"));
	std::filesystem::create_directories(dir.file("seq/image_3"));
	const char* frames[] = {"000094", "000095", "000198", "000199"};
	for (int i = 0; i < 4; i++)
		for (const auto& [side, folder] : {std::pair{"left", "image_2"}, std::pair{"right", "image_3"}})
			std::filesystem::copy_file(
				mrptDataset("stereo-calib/" + std::to_string(i) + "_" + side + ".jpg"),
				dir.file(std::string("seq/") + folder + "/" + frames[i] + ".png"));
	std::string out;
	ASSERT_EQ(runCommand(binPath("placerec-rawlog") + " import-kitti --sequence " + dir.file("seq") +
							 " --frames 94,95,198,199 --sensors stereo --out " + dir.file("d.rawlog"),
						 out),
			  0)
		<< out;
	writeFile(dir.file("t.ini"), "[vocabulary_training]\nwords = 50\n[fabmap]\nexclude_recent_places = 0\n");
	const std::string cfg = " --config " + dir.file("t.ini") + " --quiet";
	const std::string rawlog = dir.file("d.rawlog");
	ASSERT_EQ(train("vocabulary --rawlog " + rawlog + " --stream video --out " + dir.file("v.voc") + cfg, out), 0) << out;
	EXPECT_NE(out.find("video vocabulary of 50 words"), std::string::npos) << out;
	EXPECT_EQ(loadVocabulary(dir.file("v.voc"), "sift", 128).size(), 50u);
	ASSERT_EQ(train("fabmap --rawlog " + rawlog + " --stream video --vocabulary " + dir.file("v.voc") + " --out " +
						dir.file("v.fabmap") + cfg,
					out),
			  0)
		<< out;
	ASSERT_EQ(
		runCommand(
			binPath("placerec-detect") + " --rawlog " + rawlog + " --vocabulary-video " + dir.file("v.voc") +
				" --fabmap-video " + dir.file("v.fabmap") + " --out " + dir.file("run") + cfg,
			out),
		0)
		<< out;
	EXPECT_NE(out.find("  video        4       4"), std::string::npos) << "4 frames, 4 places: " << out;
	const std::string csv = readFile(dir.file("run/candidates.csv"));
	EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1 + 1 + 2 + 3) << csv;
	// A lidar vocabulary is no video vocabulary.
	EXPECT_EQ(
		runCommand(binPath("placerec-detect") + " --rawlog " + rawlog + " --vocabulary-video " + dir.file("v.voc") +
					   " --fabmap-video " + dir.file("v.fabmap") + " --vocabulary-lidar " + dir.file("v.voc") +
					   " --fabmap-lidar " + dir.file("v.fabmap") + " --out " + dir.file("run2") + cfg,
				   out),
		1);
	EXPECT_NE(out.find("vocabulary of 'sift' descriptors, expected 'vdlsd'"), std::string::npos) << out;
}
