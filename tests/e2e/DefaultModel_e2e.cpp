/* Multi-sensor place recognition (placerec). */
// The default model is shipped (share/model/), not trained at build time:
// training it again must give the same bytes, or the shipped model no
// longer is what the code and the configuration train, and the README's
// figures belong to a model nobody can make. k-means rounds by the
// nearest-centre kernel, so bytes are compared on a CPU that runs the
// kernel the model was trained with (its manifest records it).
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>

#include <filesystem>

#include "TestData.h"
#include "bow/NearestCentre.h"

using namespace placerec;
using namespace placerec::test;

namespace
{
const std::string kShipped = std::string(PLACEREC_SOURCE_DIR) + "/share/model";
const char* kModelFiles[] = {"model.ini", "lidar.voc", "lidar.fabmap", "video.voc", "video.fabmap"};
}  // namespace

// The build copied the shipped model, checked against SHA256SUMS, to where
// placerec-detect looks for it.
TEST(DefaultModel, TheBuildInstallsTheShippedFiles)
{
	const std::string built = std::string(PLACEREC_BIN_DIR) + "/../share/placerec/model/";
	for (const char* f : kModelFiles)
	{
		SCOPED_TRACE(f);
		EXPECT_EQ(readFile(built + f), readFile(kShipped + "/" + f));
	}
}

// The build's check: an intact copy is copied whole; a damaged file, or
// one missing, stops it naming the file.
TEST(DefaultModel, TheBuildRefusesAModelThatIsNotTheShippedOne)
{
	TempDir dir;
	const std::string script = std::string(PLACEREC_SOURCE_DIR) + "/share/scripts/copy-checked-model.cmake";
	const auto copyChecked = [&](const std::string& model, std::string& log) {
		return runCommand("cmake -DMODEL_DIR=" + model + " -DOUT_DIR=" + dir.file("out") + " -P " + script, log);
	};
	const std::string model = dir.file("model");
	std::filesystem::create_directories(model);
	for (const char* f : kModelFiles) std::filesystem::copy_file(kShipped + "/" + f, model + "/" + f);
	std::filesystem::copy_file(kShipped + "/SHA256SUMS", model + "/SHA256SUMS");
	std::string log;
	ASSERT_EQ(copyChecked(model, log), 0) << log;
	for (const char* f : kModelFiles) EXPECT_EQ(readFile(dir.file("out/") + f), readFile(kShipped + "/" + f)) << f;

	std::string voc = readFile(model + "/lidar.voc");
	voc[voc.size() / 2] = char(voc[voc.size() / 2] ^ 1);
	writeFile(model + "/lidar.voc", voc);
	EXPECT_NE(copyChecked(model, log), 0);
	EXPECT_NE(log.find(model + "/lidar.voc: SHA-256"), std::string::npos) << log;

	std::filesystem::copy_file(kShipped + "/lidar.voc", model + "/lidar.voc", std::filesystem::copy_options::overwrite_existing);
	std::filesystem::remove(model + "/video.fabmap");
	EXPECT_NE(copyChecked(model, log), 0);
	EXPECT_NE(log.find("video.fabmap: missing"), std::string::npos) << log;
}

TEST(DefaultModel, TrainingItAgainGivesTheShippedBytes)
{
	const mrpt::config::CConfigFile manifest(kShipped + "/model.ini");
	const std::string trained_with = manifest.read_string("model", "nearest_centre_kernel", "");
	const std::string here = detail::kernelName(detail::fastestKernel());
	ASSERT_FALSE(trained_with.empty()) << "the shipped manifest records its kernel";
	if (trained_with != here)
		GTEST_SKIP() << "the shipped model was trained with the " << trained_with << " kernel; this CPU runs "
					 << here << ", which rounds k-means' near-ties differently";
	TempDir out;
	std::string log;
	const int status = runCommand(
		"bash " + std::string(PLACEREC_SOURCE_DIR) + "/share/scripts/train-default-model.sh --bin " +
			PLACEREC_BIN_DIR + " " + out.path(),
		log);
	ASSERT_EQ(status, 0) << log;
	for (const char* f : kModelFiles)
	{
		SCOPED_TRACE(f);
		EXPECT_TRUE(readFile(out.file(f)) == readFile(kShipped + "/" + f))
			<< "share/model/" << f << " is not what the code trains now: ship it again "
			<< "(share/scripts/train-default-model.sh --ship) and measure the held-out worlds with it";
	}
}
