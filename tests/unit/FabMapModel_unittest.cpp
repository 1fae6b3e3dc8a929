/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/InputError.h>

#include "SyntheticAppearance.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
FabMapModel smallModel()
{
	SyntheticScenes scenes(200, 20, 9);
	std::vector<WordIds> training;
	for (int i = 0; i < 100; i++) training.push_back(scenes.observe(scenes.makePlace()));
	return learnFabMapModel(training, 200, 1.0, 30, "sha256:feedbeef");
}
}  // namespace

TEST(FabMapModel, FileRoundTripIsExact)
{
	const FabMapModel m = smallModel();
	EXPECT_EQ(m.new_place_samples.size(), 30u);
	TempDir dir;
	saveFabMapModel(dir.file("m.fabmap"), m);
	const FabMapModel back = loadFabMapModel(dir.file("m.fabmap"));
	EXPECT_EQ(back.vocabulary_id, m.vocabulary_id);
	EXPECT_EQ(back.tree.root, m.tree.root);
	EXPECT_EQ(back.tree.parent, m.tree.parent);
	EXPECT_EQ(back.tree.p_present, m.tree.p_present);
	EXPECT_EQ(back.tree.p_present_given_parent_absent, m.tree.p_present_given_parent_absent);
	EXPECT_EQ(back.tree.p_present_given_parent_present, m.tree.p_present_given_parent_present);
	EXPECT_EQ(back.tree.child_words, m.tree.child_words);
	EXPECT_EQ(back.new_place_samples, m.new_place_samples);
	// Saving the loaded model gives the same bytes.
	saveFabMapModel(dir.file("n.fabmap"), back);
	EXPECT_EQ(readFile(dir.file("n.fabmap")), readFile(dir.file("m.fabmap")));
}

TEST(FabMapModel, BadFilesAreErrorsNamingTheFile)
{
	TempDir dir;
	saveFabMapModel(dir.file("m.fabmap"), smallModel());
	const std::string bytes = readFile(dir.file("m.fabmap"));
	auto expect = [&](const std::string& name, const std::string& content, const std::string& what) {
		writeFile(dir.file(name), content);
		const std::string msg = inputErrorMessage([&] { loadFabMapModel(dir.file(name)); });
		EXPECT_NE(msg.find(dir.file(name)), std::string::npos) << msg;
		EXPECT_NE(msg.find(what), std::string::npos) << msg;
	};
	expect("truncated.fabmap", bytes.substr(0, bytes.size() - 100), "truncated");
	std::string flipped = bytes;
	flipped[bytes.size() / 2] ^= 0x40;
	expect("corrupt.fabmap", flipped, "checksum");
	std::string other_version = bytes;
	other_version[8] = 9;
	expect("version.fabmap", other_version, "version 9");
	expect("text.fabmap", "hello", "not a placerec FAB-MAP model file");
	EXPECT_NE(inputErrorMessage([&] { loadFabMapModel(dir.file("none.fabmap")); }).find("cannot open"), std::string::npos);
}

TEST(FabMapModel, ATreeThatDoesNotMatchItsVocabularyIsRejected)
{
	FabMapModel m = smallModel();
	m.tree.parent.push_back(0);	 // one word more in the links than in the statistics
	TempDir dir;
	EXPECT_THROW(saveFabMapModel(dir.file("m.fabmap"), m), std::invalid_argument);
	FabMapModel bad_sample = smallModel();
	bad_sample.new_place_samples[0].push_back(500);
	EXPECT_THROW(bad_sample.validate(), std::invalid_argument);
	EXPECT_THROW(learnFabMapModel({}, 100, 1.0, 10), std::invalid_argument) << "empty training set";
}
