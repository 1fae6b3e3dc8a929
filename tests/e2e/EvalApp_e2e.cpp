/* Multi-sensor place recognition (placerec). */
// placerec-eval over a real placerec-detect run of a short simulated drive:
// its counts agree with the detector's own, every output is written, and
// bad input is refused without touching earlier outputs.
#include <gtest/gtest.h>
#include <placerec/app/CommandLine.h>
#include <placerec/io/InputError.h>

#include <filesystem>
#include <sstream>

#include "DetectApp.h"
#include "EvalApp.h"
#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
/** One detect run shared by the tests (simulating and detecting take ~15 s). */
struct DetectedRun
{
	TempDir dir;
	DetectSummary summary;
	DetectedRun()
	{
		std::string out;
		const std::string sim = binPath("placerec-rawlog") +
								" simulate --profile urban --seed 27 --length 400 --max-frames 60 --rate 0.9 --speed 10"
								" --azimuth-resolution 0.5 --image-format jpg --out " +
								dir.file("d");
		if (runCommand(sim, out) != 0) throw std::runtime_error(out);
		DetectApp app;
		std::ostringstream printed, warnings;
		app.initialize({"--rawlog", dir.file("d/drive.rawlog"), "--out", dir.file("run")}, printed);
		app.run(printed, warnings);
		summary = app.summary();
	}
};

const DetectedRun& detectedRun()
{
	static const DetectedRun r;
	return r;
}

Evaluation evaluate(const std::vector<std::string>& args, std::string& printed)
{
	EvalApp app;
	std::ostringstream out;
	EXPECT_TRUE(app.initialize(args, out));
	EXPECT_EQ(app.run(out), 0);
	printed = out.str();
	return app.evaluation();
}
}  // namespace

TEST(EvalApp, CountsAgreeWithTheDetectorAndEveryOutputIsWritten)
{
	const auto& r = detectedRun();
	ASSERT_GT(r.summary.fused.accepted, 0u) << "the drive closes loops";
	std::string printed;
	// The run's report names its ground truth: no --ground-truth needed.
	const Evaluation e = evaluate({"--run", r.dir.file("run"), "--out", r.dir.file("eval"), "--thresholds", "0.999,0.99"}, printed);
	std::cout << printed;
	for (const auto& s : r.summary.streams)
	{
		const auto* c = e.column(s.stream);
		ASSERT_TRUE(c) << s.stream;
		EXPECT_EQ(c->loops.size(), s.accepted) << s.stream;
	}
	EXPECT_EQ(e.column("run")->loops.size(), r.summary.fused.accepted);
	EXPECT_EQ(e.column("OR")->loops.size(), r.summary.fused.accepted) << "the run fused with OR, the default";
	EXPECT_EQ(e.column("OR")->false_positives, 0u);
	EXPECT_GT(e.revisit_queries.size(), e.column("OR")->recalled_queries);

	for (const char* f : {"pr_curve.png", "trajectory_eval.png", "transform_error_m.png", "transform_error_deg.png"})
		EXPECT_EQ(readFile(r.dir.file(std::string("eval/") + f)).substr(1, 3), "PNG") << f;
	const std::string table = readFile(r.dir.file("eval/table.md"));
	EXPECT_NE(table.find("| | Video | Lidar | OR | AND |"), std::string::npos) << table;
	EXPECT_NE(table.find("| True positives | "), std::string::npos);
	const std::string json = readFile(r.dir.file("eval/eval.json"));
	for (const char* key : {"\"columns\": [", "\"name\": \"OR\"", "\"curves\": [", "\"recall_at_full_precision\"",
							"\"name\": \"lidar, FAB-MAP only\""})
		EXPECT_NE(json.find(key), std::string::npos) << key;
	const std::string sweep = readFile(r.dir.file("eval/threshold_sweep.md"));
	EXPECT_NE(sweep.find("| 0.999 |"), std::string::npos) << sweep;
}

TEST(EvalApp, BadInputIsRefusedAndEarlierOutputsStay)
{
	const auto& r = detectedRun();
	TempDir dir;
	fs::copy(r.dir.file("run"), dir.file("run"));
	std::string printed;
	evaluate({"--run", dir.file("run")}, printed);
	const std::string table = readFile(dir.file("run/table.md"));

	auto failure = [](const std::vector<std::string>& args) {
		EvalApp app;
		std::ostringstream out;
		try
		{
			app.initialize(args, out);
			app.run(out);
		}
		catch (const std::exception& e)
		{
			return std::string(e.what());
		}
		return std::string("no error");
	};
	EXPECT_NE(failure({"--run", dir.file("d")}).find("is not a folder"), std::string::npos);
	EXPECT_NE(failure({"--run", dir.path()}).find("is not an output folder of placerec-detect"), std::string::npos);
	EXPECT_NE(failure({"--run", dir.file("run"), "--threshold", "1.5"}).find("not a probability"), std::string::npos);

	const std::string loops = readFile(dir.file("run/loops.csv"));
	writeFile(dir.file("run/loops.csv"), loops.substr(0, loops.size() - 30));
	const std::string truncated = failure({"--run", dir.file("run")});
	EXPECT_NE(truncated.find("loops.csv: line"), std::string::npos) << truncated;
	EXPECT_EQ(readFile(dir.file("run/table.md")), table) << "the earlier evaluation is untouched";

	writeFile(dir.file("run/loops.csv"), loops);
	writeFile(dir.file("run/report.json"), "{}\n");
	EXPECT_NE(failure({"--run", dir.file("run")}).find("give --ground-truth"), std::string::npos);
	EXPECT_NE(failure({"--run", dir.file("run"), "--ground-truth", dir.file("none.txt")}).find("none.txt"),
			  std::string::npos);
}
