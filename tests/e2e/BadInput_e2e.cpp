/* Multi-sensor place recognition (placerec). */
// Bad input, tool by tool, as a user meets it. Every case runs the tool as
// a command and expects what a user needs from it: a message that names the
// file and says what is wrong, an exit status of 1 (bad input) or 2 (bad
// command line) and never a crash or a signal, no MRPT exception banner,
// and, where the tool writes a run folder, the earlier run's files as they
// were. Input the pipeline can live with (a cut recording, a dark image, an
// empty scan, a missing image) is processed with a warning instead.
//
// The README's "Bad input" table lists these cases.
#include <gtest/gtest.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/RawlogWriter.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
struct ToolRun
{
	int status = -1;
	std::string output;
};

/** `tool ARGS`, stdout and stderr together. */
ToolRun run(const std::string& tool, const std::string& args)
{
	ToolRun r;
	r.status = runCommand(binPath(tool) + " " + args, r.output);
	return r;
}

/** What no message to a user may hold. */
void expectNoCrashText(const ToolRun& r)
{
	for (const char* text : {"====", "terminate called", "what():", "Segmentation", "Aborted", "core dumped",
							 "AddressSanitizer", "runtime error:"})
		EXPECT_EQ(r.output.find(text), std::string::npos) << "'" << text << "' in:\n" << r.output;
}

/** Refused: exit status `status`, each of `mentions` in the message. */
void expectRefused(const ToolRun& r, const std::vector<std::string>& mentions, int status = 1)
{
	EXPECT_EQ(r.status, status) << r.output;
	for (const auto& m : mentions) EXPECT_NE(r.output.find(m), std::string::npos) << "'" << m << "' not in:\n" << r.output;
	expectNoCrashText(r);
}

/** Processed with a warning that holds each of `mentions`. */
void expectWarned(const ToolRun& r, const std::vector<std::string>& mentions)
{
	EXPECT_EQ(r.status, 0) << r.output;
	EXPECT_NE(r.output.find("warning: "), std::string::npos) << r.output;
	for (const auto& m : mentions) EXPECT_NE(r.output.find(m), std::string::npos) << "'" << m << "' not in:\n" << r.output;
	expectNoCrashText(r);
}

/** Every file of a folder (names starting with a dot too) and its bytes. */
std::map<std::string, std::string> contents(const std::string& dir)
{
	std::map<std::string, std::string> files;
	for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = readFile(e.path().string());
	return files;
}

/** The short simulated drive every case starts from (4 frames, lidar and
 * stereo, odometry, GPS and ground truth), simulated once. */
class BadInput : public ::testing::Test
{
   protected:
	static void SetUpTestSuite()
	{
		s_dir = std::make_unique<TempDir>();
		const ToolRun sim = run(
			"placerec-rawlog", "simulate --profile urban --seed 5 --length 60 --max-frames 4 --out " + s_dir->file("drive"));
		ASSERT_EQ(sim.status, 0) << sim.output;
	}
	static void TearDownTestSuite() { s_dir.reset(); }

	static std::string drive() { return s_dir->file("drive/drive.rawlog"); }

	/** A run folder holding a good run of the drive: the earlier results a
	 * failed run must leave alone. */
	std::string earlierRun()
	{
		const std::string out = m_tmp.file("run");
		const ToolRun r = run("placerec-detect", "--quiet --rawlog " + drive() + " --out " + out);
		EXPECT_EQ(r.status, 0) << r.output;
		return out;
	}

	/** placerec-detect of `rawlog` into the earlier run's folder. */
	ToolRun detect(const std::string& rawlog, const std::string& more = "")
	{
		return run("placerec-detect", "--quiet --rawlog " + rawlog + " --out " + m_tmp.file("run") + " " + more);
	}

	/** A copy of the drive (rawlog and images) under `name`/, each
	 * observation passed through `edit` on the way. */
	std::string editedDrive(const std::string& name, const std::function<void(mrpt::obs::CObservation&)>& edit)
	{
		const std::string dir = m_tmp.file(name), rawlog = dir + "/drive.rawlog";
		fs::create_directories(dir);
		fs::copy(s_dir->file("drive/drive_Images"), dir + "/drive_Images");
		fs::copy_file(s_dir->file("drive/ground_truth.txt"), dir + "/ground_truth.txt");
		RawlogReader in(drive());
		RawlogWriter out(rawlog);
		for (RawlogItem item; in.next(item);)
		{
			edit(*item.observation);
			out.write(*item.observation);
		}
		out.close();
		return rawlog;
	}

	/** The drive's images folder in a copy made by editedDrive. */
	std::string imagesOf(const std::string& rawlog) { return imagesDirectoryFor(rawlog); }

	TempDir m_tmp;
	static std::unique_ptr<TempDir> s_dir;
};
std::unique_ptr<TempDir> BadInput::s_dir;

void forEachImage(const std::string& images_dir, const std::string& side, const std::function<void(const std::string&)>& f)
{
	for (const auto& e : fs::directory_iterator(images_dir))
		if (e.path().filename().string().find("_" + side + ".") != std::string::npos) f(e.path().string());
}

auto nothing = [](mrpt::obs::CObservation&) {};
}  // namespace

// ---- Rawlogs ----------------------------------------------------------------

TEST_F(BadInput, MissingEmptyAndNonRawlogFilesAreRefusedByName)
{
	const std::string run_dir = earlierRun();
	const auto before = contents(run_dir);
	expectRefused(detect(m_tmp.file("none.rawlog")), {m_tmp.file("none.rawlog") + ": rawlog file does not exist"});
	writeFile(m_tmp.file("empty.rawlog"), "");
	expectRefused(detect(m_tmp.file("empty.rawlog")), {m_tmp.file("empty.rawlog") + ": rawlog file is empty"});
	writeFile(m_tmp.file("notes.rawlog"), "frame 1: left.png right.png\n");
	expectRefused(detect(m_tmp.file("notes.rawlog")), {m_tmp.file("notes.rawlog") + ": not an MRPT rawlog"});
	EXPECT_EQ(contents(run_dir), before);
}

TEST_F(BadInput, ARawlogCutAnywhereGivesTheDriveUpToTheCut)
{
	const std::string whole = readFile(drive());
	fs::create_directory_symlink(s_dir->file("drive/drive_Images"), m_tmp.file("cut_Images"));
	for (const double at : {0.3, 0.55, 0.8, 0.999})
	{
		SCOPED_TRACE(at);
		writeFile(m_tmp.file("cut.rawlog"), whole.substr(0, size_t(double(whole.size()) * at)));
		const ToolRun r = detect(m_tmp.file("cut.rawlog"));
		expectWarned(r, {m_tmp.file("cut.rawlog") + ": truncated rawlog: it ends inside entry"});
		const std::string report = readFile(m_tmp.file("run/report.json"));
		EXPECT_NE(report.find("\"input_complete\": false"), std::string::npos) << report;
		EXPECT_NE(report.find("\"kind\": \"cut\""), std::string::npos) << report;
		EXPECT_FALSE(fs::exists(m_tmp.file("run/loops.csv.partial")));
	}
}

TEST_F(BadInput, ACorruptRecordEndsTheDriveThereWithAWarning)
{
	// Bytes overwritten part way into the (compressed) file: the records
	// before them are the drive.
	std::string bytes = readFile(drive());
	bytes.replace(bytes.size() / 2, 16, std::string(16, '\0'));
	fs::create_directory_symlink(s_dir->file("drive/drive_Images"), m_tmp.file("flipped_Images"));
	writeFile(m_tmp.file("flipped.rawlog"), bytes);
	const ToolRun r = detect(m_tmp.file("flipped.rawlog"));
	EXPECT_EQ(r.status, 0) << r.output;
	EXPECT_NE(r.output.find("warning: " + m_tmp.file("flipped.rawlog") + ": "), std::string::npos) << r.output;
	EXPECT_NE(r.output.find(" rawlog"), std::string::npos) << r.output;
	const std::string report = readFile(m_tmp.file("run/report.json"));
	EXPECT_NE(report.find("\"input_complete\": false"), std::string::npos) << report;
	expectNoCrashText(r);
}

TEST_F(BadInput, ARawlogWithoutTheSensorsThePipelineReadsIsRefused)
{
	// mrpt-common's 2-D laser log: odometry and planar scans only.
	const std::string run_dir = earlierRun();
	const auto before = contents(run_dir);
	const std::string laser = mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog");
	expectRefused(detect("'" + laser + "'"), {laser + ": no frame the pipeline can use", "placerec-rawlog info"});
	EXPECT_EQ(contents(run_dir), before);
}

TEST_F(BadInput, AGroundTruthFileOfAnotherFormatBesideTheRawlogIsAWarningNamedItIsAnError)
{
	const std::string rawlog = editedDrive("other", nothing);
	const std::string beside = fs::path(rawlog).parent_path() / "ground_truth.txt";
	writeFile(beside, "0.0 1.0 2.0 0.5\n");  // time x y phi: MRPT's 2-D ground truth
	const ToolRun found = detect(rawlog);
	expectWarned(found, {beside + ": line 1", "the run goes on without ground truth"});
	EXPECT_NE(readFile(m_tmp.file("run/report.json")).find("\"ground_truth\": \"\""), std::string::npos);
	expectRefused(detect(rawlog, "--ground-truth " + beside), {beside + ": line 1"});
}

// ---- Lidar scans -------------------------------------------------------------

TEST_F(BadInput, EmptyScansAreFramesWithoutLidarFeatures)
{
	// Every sweep came back with no returns (a covered sensor).
	const std::string rawlog = editedDrive("empty_scans", [](mrpt::obs::CObservation& o) {
		if (auto* scan = dynamic_cast<mrpt::obs::CObservationRotatingScan*>(&o)) scan->rangeImage.setZero();
	});
	const ToolRun r = detect(rawlog);
	expectWarned(r, {"the lidar stream found no features (empty scan or blank image)"});
	EXPECT_NE(readFile(m_tmp.file("run/frames.csv")).find("\n0,1782043200.000000,0,"), std::string::npos)
		<< readFile(m_tmp.file("run/frames.csv"));
}

TEST_F(BadInput, NanAndInfinitePointsOfAPointCloudFileAreDropped)
{
	// An ASCII PCD whose "no return" points are NaN or infinite, as some
	// drivers write them, imported and run.
	std::string pcd = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1240\nHEIGHT 1\n"
					  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1240\nDATA ascii\n";
	for (int i = 0; i < 1200; i++)
		pcd += std::to_string(10 * std::cos(i * 0.005)) + " " + std::to_string(10 * std::sin(i * 0.005)) + " " +
			   std::to_string(-1.5 + (i % 40) * 0.1) + "\n";
	for (int i = 0; i < 20; i++) pcd += "nan nan nan\n";
	for (int i = 0; i < 20; i++) pcd += "inf 1 -inf\n";
	writeFile(m_tmp.file("a.pcd"), pcd);
	writeFile(m_tmp.file("b.pcd"), pcd);
	const ToolRun imported = run("placerec-rawlog", "import-clouds --out " + m_tmp.file("nan.rawlog") + " " +
														m_tmp.file("a.pcd") + " " + m_tmp.file("b.pcd"));
	ASSERT_EQ(imported.status, 0) << imported.output;
	const ToolRun r = detect(m_tmp.file("nan.rawlog"));
	EXPECT_EQ(r.status, 0) << r.output;
	expectNoCrashText(r);
	const std::string frames = readFile(m_tmp.file("run/frames.csv"));
	EXPECT_NE(frames.find("\n0,0.000000,1200,"), std::string::npos) << "the finite points only:\n" << frames;
}

// ---- Stereo images -----------------------------------------------------------

TEST_F(BadInput, BlackAndSaturatedImagesAreFramesWithoutVideoFeatures)
{
	for (const int value : {0, 255})
	{
		SCOPED_TRACE(value);
		const std::string rawlog = editedDrive("flat" + std::to_string(value), nothing);
		for (const char* side : {"left", "right"})
			forEachImage(imagesOf(rawlog), side, [&](const std::string& path) {
				const cv::Mat img = cv::imread(path);
				cv::imwrite(path, cv::Mat(img.size(), img.type(), cv::Scalar::all(value)));
			});
		const ToolRun r = detect(rawlog);
		expectWarned(r, {"the video stream found no features (empty scan or blank image)"});
	}
}

TEST_F(BadInput, StereoPairsOfDifferentSizesAreSkippedByName)
{
	const std::string rawlog = editedDrive("sizes", nothing);
	forEachImage(imagesOf(rawlog), "right", [&](const std::string& path) {
		const cv::Mat img = cv::imread(path);
		cv::imwrite(path, img(cv::Rect(0, 0, img.cols / 2, img.rows / 2)).clone());
	});
	const ToolRun r = detect(rawlog);
	expectWarned(r, {rawlog + " (entry ", "has images of unequal size (left 640x480, right 320x240)",
					 "the rawlog has no stereo images: the video stream did not run"});
	EXPECT_NE(readFile(m_tmp.file("run/report.json")).find("\"bad_observations_skipped\": 4"), std::string::npos);
}

TEST_F(BadInput, AZeroOrNegativeBaselineIsSkippedByName)
{
	for (const double baseline : {0.0, -0.24})
	{
		SCOPED_TRACE(baseline);
		const std::string rawlog = editedDrive("baseline", [&](mrpt::obs::CObservation& o) {
			if (auto* s = dynamic_cast<mrpt::obs::CObservationStereoImages*>(&o))
				s->rightCameraPose = mrpt::poses::CPose3DQuat(mrpt::poses::CPose3D(baseline, 0, 0, 0, 0, 0));
		});
		const ToolRun r = detect(rawlog);
		expectWarned(r, {rawlog + " (entry ", "has a baseline of " + mrpt::format("%g", baseline) + " m",
						 "the right camera to the right of the left one"});
		fs::remove_all(m_tmp.file("baseline"));
	}
}

TEST_F(BadInput, MissingAndUndecodableImagesAreSkippedByName)
{
	const std::string rawlog = editedDrive("images", nothing);
	const std::string missing = imagesOf(rawlog) + "/STEREO_000001_left.png";
	const std::string garbage = imagesOf(rawlog) + "/STEREO_000002_right.png";
	fs::remove(missing);
	writeFile(garbage, "\x89PNG\r\n\x1a\n then the disk failed");
	const ToolRun r = detect(rawlog);
	expectWarned(r, {missing + ": the left image of a stereo pair in " + rawlog + " (entry ", "does not exist",
					 garbage + ": the right image does not decode as an image"});
	EXPECT_NE(readFile(m_tmp.file("run/report.json")).find("\"bad_observations_skipped\": 2"), std::string::npos);
}

// ---- Models -------------------------------------------------------------------

class BadModel : public BadInput
{
   protected:
	/** A copy of the default model's folder. */
	std::string modelCopy()
	{
		const std::string dir = m_tmp.file("model");
		fs::create_directories(dir);
		for (const auto& e : fs::directory_iterator(fs::path(PLACEREC_SAMPLE_RAWLOG).parent_path().parent_path() / "model"))
			fs::copy_file(e.path(), dir + "/" + e.path().filename().string());
		return dir;
	}
};

TEST_F(BadModel, ACorruptVocabularyIsRefusedByName)
{
	const std::string run_dir = earlierRun();
	const auto before = contents(run_dir);
	const std::string model = modelCopy();
	std::string voc = readFile(model + "/lidar.voc");
	voc[voc.size() / 2] ^= 0x40;
	writeFile(model + "/lidar.voc", voc);
	expectRefused(detect(drive(), "--model " + model + "/model.ini"), {model + "/lidar.voc: vocabulary file is corrupt"});
	writeFile(model + "/video.fabmap", readFile(model + "/video.fabmap").substr(0, 100));
	writeFile(model + "/lidar.voc", readFile(fs::path(PLACEREC_SAMPLE_RAWLOG).parent_path().parent_path() / "model/lidar.voc"));
	expectRefused(detect(drive(), "--model " + model + "/model.ini"), {model + "/video.fabmap"});
	EXPECT_EQ(contents(run_dir), before);
}

TEST_F(BadModel, AFabMapModelOfAnotherVocabularyIsRefusedByName)
{
	const std::string model = modelCopy();
	fs::copy_file(model + "/video.fabmap", model + "/lidar.fabmap", fs::copy_options::overwrite_existing);
	expectRefused(detect(drive(), "--model " + model + "/model.ini"),
				  {model + "/lidar.fabmap: FAB-MAP model is for vocabulary 'sift:", "not for " + model + "/lidar.voc"});
}

TEST_F(BadModel, AManifestNamingAMissingFileOrOfAnotherFormatIsRefusedByName)
{
	const std::string model = modelCopy();
	fs::remove(model + "/video.voc");
	expectRefused(detect(drive(), "--model " + model + "/model.ini"), {model + "/video.voc"});
	writeFile(model + "/model.ini", "[model]\nformat = 7\nstreams = lidar\n");
	expectRefused(detect(drive(), "--model " + model + "/model.ini"), {model + "/model.ini", "format"});
}

// ---- Configuration ----------------------------------------------------------

TEST_F(BadInput, MalformedConfigurationIsRefusedNamingFileLineAndKey)
{
	const std::string run_dir = earlierRun();
	const auto before = contents(run_dir);
	const std::string ini = m_tmp.file("bad.ini");
	const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
		{"[fabmap\nnew_place_prior = 0.5\n", {ini + ":1: section header without its closing ']'"}},
		{"[fabmap]\nnew_place_prior = 0.5\nnew_place_prior = 0.6\n",
		 {ini + ":3: key 'new_place_prior' set twice in [fabmap] (first on line 2)"}},
		{"[fabmap]\nnew_place_prior = half\n", {ini + ": section [fabmap], key 'new_place_prior': 'half' is not a number"}},
		{"[fabmap]\nnew_place_prior = 2\n", {ini + ": section [fabmap], key 'new_place_prior': 2 is out of range [1e-06, 0.999999]"}},
		{"[lidar_reading]\nmin_rang_m = 2\n", {ini, "min_rang_m", "min_range_m"}},
		{"[no_such_section]\nx = 1\n", {ini, "no_such_section"}},
	};
	for (const auto& [text, mentions] : cases)
	{
		SCOPED_TRACE(text);
		writeFile(ini, text);
		expectRefused(detect(drive(), "--config " + ini), mentions);
		expectRefused(run("placerec-train", "model --config " + ini + " --rawlog " + drive() + " --out " + m_tmp.file("m")),
					  mentions);
	}
	EXPECT_EQ(contents(run_dir), before);
	EXPECT_FALSE(fs::exists(m_tmp.file("m")));
}

// ---- Output folders -----------------------------------------------------------

TEST_F(BadInput, AnOutputFolderThatCannotBeCreatedIsRefusedBeforeAnyWork)
{
	writeFile(m_tmp.file("a_file"), "x");
	const ToolRun r = run("placerec-detect", "--quiet --rawlog " + drive() + " --out " + m_tmp.file("a_file/run"));
	expectRefused(r, {m_tmp.file("a_file/run") + ": output folder cannot be created"});
	EXPECT_EQ(readFile(m_tmp.file("a_file")), "x");
}

TEST_F(BadInput, AFullDiskFailsTheRunAndLeavesTheEarlierRunWhole)
{
	// A file-size limit makes writes fail as a full disk does (EFBIG instead
	// of ENOSPC), with SIGXFSZ ignored so the write reports it.
	const std::string run_dir = earlierRun();
	const auto before = contents(run_dir);
	const std::string other = editedDrive("other", nothing);
	ToolRun r;
	r.status = runCommand("trap '' XFSZ; ulimit -f 16; " + binPath("placerec-detect") + " --quiet --rawlog " + other +
							  " --out " + run_dir,
						  r.output);
	expectRefused(r, {run_dir + "/", ": write failed (File too large)"});
	EXPECT_EQ(r.output.find(".placerec-staging"), std::string::npos) << "names the output, not its staging copy";
	EXPECT_EQ(contents(run_dir), before) << "every earlier file as it was, nothing of the failed run left";
}

// Ctrl-C (SIGINT) or SIGTERM during a run ends the drive at the next
// record: the results are written for the frames read and marked as
// stopped, with the shell's exit status for the signal (130, 143), and
// nothing temporary is left.
TEST_F(BadInput, SigintAndSigtermEndTheRunWithCompleteOutputsMarkedStopped)
{
	for (const int signal : {SIGINT, SIGTERM})
	{
		SCOPED_TRACE(signal);
		// The bundled sample drive (155 frames), stopped once its loops come.
		const std::string out = m_tmp.file("run" + std::to_string(signal)), log = m_tmp.file("log.txt");
		const std::string exe = binPath("placerec-detect");
		const pid_t pid = ::fork();
		ASSERT_GE(pid, 0);
		if (pid == 0)
		{
			if (!std::freopen(log.c_str(), "w", stdout) || ::dup2(::fileno(stdout), 2) < 0) ::_exit(126);
			::execl(exe.c_str(), exe.c_str(), "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
			::_exit(127);
		}
		auto rows = [&] {
			std::ifstream in(out + "/loops.csv.partial");
			return size_t(std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
		};
		const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
		while (rows() < 6 && std::chrono::steady_clock::now() < deadline)
			std::this_thread::sleep_for(std::chrono::milliseconds(100));
		ASSERT_EQ(::kill(pid, signal), 0);
		int status = 0;
		ASSERT_EQ(::waitpid(pid, &status, 0), pid);
		const std::string printed = readFile(log);
		ASSERT_TRUE(WIFEXITED(status)) << printed;
		EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << printed;
		EXPECT_NE(printed.find("warning: stopped by signal " + std::to_string(signal)), std::string::npos) << printed;
		expectNoCrashText({0, printed});

		const std::string report = readFile(out + "/report.json");
		EXPECT_NE(report.find("\"input_complete\": false"), std::string::npos) << report;
		EXPECT_NE(report.find("\"stopped\": true"), std::string::npos) << report;
		const std::string frames = readFile(out + "/frames.csv");
		const size_t frame_rows = size_t(std::count(frames.begin(), frames.end(), '\n')) - 1;
		EXPECT_GT(frame_rows, 0u);
		EXPECT_LT(frame_rows, 155u) << "stopped before the drive's end";
		EXPECT_NE(report.find("\"frames\": " + std::to_string(frame_rows) + ","), std::string::npos) << report;
		const std::string loops = readFile(out + "/loops.csv");
		EXPECT_GT(std::count(loops.begin(), loops.end(), '\n'), 5) << "the loops found before the signal";
		for (const auto& [name, bytes] : contents(out))
		{
			EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
			EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
			EXPECT_EQ(name.find(".placerec-staging"), std::string::npos) << name;
		}
	}
}

// ---- The other tools ------------------------------------------------------------

TEST_F(BadInput, EvalRefusesAMissingOrTruncatedRunFolderByName)
{
	const std::string run_dir = earlierRun();
	expectRefused(run("placerec-eval", "--run " + m_tmp.file("none")), {m_tmp.file("none") + ": is not a folder"});
	std::ofstream(run_dir + "/loops.csv", std::ios::app) << "12,3,0.5";
	expectRefused(run("placerec-eval", "--run " + run_dir), {run_dir + "/loops.csv: line ", "fields, expected 18"});
	writeFile(m_tmp.file("gt.txt"), "1.0 2.0 3.0\n");
	expectRefused(run("placerec-eval", "--run " + earlierRun() + " --ground-truth " + m_tmp.file("gt.txt")),
				  {m_tmp.file("gt.txt") + ": line 1: expected 'timestamp x y z qx qy qz qw'"});
}

TEST_F(BadInput, MatchRefusesFramesTheDriveDoesNotHave)
{
	expectRefused(run("placerec-match", "--rawlog " + drive() + " --frames 99,0"),
				  {drive() + ": has no frame 99 (it has 4 frames)"});
	expectRefused(run("placerec-match", "--rawlog " + drive() + " --frames -1,0"), {"--frames: '-1' is not a frame index"}, 2);
}

TEST_F(BadInput, TrainRefusesARawlogWithoutTheStreamsSensor)
{
	const std::string laser = mrptDataset("2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog");
	expectRefused(run("placerec-train", "model --rawlog '" + laser + "' --out " + m_tmp.file("m")),
				  {laser + ": no video frames with features to train a vocabulary on"});
	EXPECT_FALSE(fs::exists(m_tmp.file("m/model.ini")));
}

TEST_F(BadInput, ImportersRefuseMalformedKittiAndCloudFilesByName)
{
	fs::create_directories(m_tmp.file("seq/velodyne"));
	writeFile(m_tmp.file("seq/calib.txt"), "P0: 1 2 3\n");
	expectRefused(run("placerec-rawlog", "import-kitti --sequence " + m_tmp.file("seq") + " --out " + m_tmp.file("k.rawlog")),
				  {m_tmp.file("seq/calib.txt") + ": calibration 'P0:' does not hold 12 numbers"});
	writeFile(m_tmp.file("scan.bin"), std::string(100, '\1'));
	expectRefused(run("placerec-rawlog", "import-clouds --out " + m_tmp.file("c.rawlog") + " " + m_tmp.file("scan.bin")),
				  {m_tmp.file("scan.bin") + ": KITTI scan size 100 bytes is not a multiple of 16"});
	writeFile(m_tmp.file("scan.pcd"), "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\n"
									  "HEIGHT 1\nPOINTS 1000000\nDATA binary\nshort");
	expectRefused(run("placerec-rawlog", "import-clouds --out " + m_tmp.file("c.rawlog") + " " + m_tmp.file("scan.pcd")),
				  {m_tmp.file("scan.pcd")});
	EXPECT_FALSE(fs::exists(m_tmp.file("k.rawlog")));
	EXPECT_FALSE(fs::exists(m_tmp.file("c.rawlog")));
}

TEST_F(BadInput, RawlogInfoDescribesACutRawlogUpToItsCut)
{
	const std::string whole = readFile(drive());
	writeFile(m_tmp.file("cut.rawlog"), whole.substr(0, whole.size() / 2));
	const ToolRun r = run("placerec-rawlog", "info " + m_tmp.file("cut.rawlog"));
	EXPECT_EQ(r.status, 0) << r.output;
	EXPECT_NE(r.output.find("truncated rawlog: it ends inside entry"), std::string::npos) << r.output;
	EXPECT_NE(r.output.find("mrpt::obs::CObservationStereoImages"), std::string::npos) << r.output;
	expectNoCrashText(r);
}

TEST_F(BadInput, CommandLinesWithSignedOrFractionalCountsAreUsageErrors)
{
	const std::string out = " --out " + m_tmp.file("sim");
	expectRefused(run("placerec-rawlog", "simulate --profile urban --seed -3" + out),
				  {"--seed must be a non-negative integer (got '-3')"}, 2);
	expectRefused(run("placerec-rawlog", "simulate --profile urban --seed 3 --max-frames 2.5" + out),
				  {"--max-frames expects a whole number of 0 or more, got '2.5'"}, 2);
	expectRefused(run("placerec-detect", "--rawlg " + drive()), {"--rawlg"}, 2);
	expectRefused(run("placerec-trial", "nosuch"), {"unknown trial 'nosuch' (valid: urban, rural, lighting)"}, 2);
	expectRefused(run("placerec-graphslam", "--rawlog " + drive()), {"missing required option --ini"}, 2);
	EXPECT_FALSE(fs::exists(m_tmp.file("sim")));
}

TEST_F(BadInput, TheViewerRefusesAMissingFolderAndAMissingDisplayClearly)
{
	expectRefused(run("placerec-viewer", m_tmp.file("none")), {m_tmp.file("none") + ": is not a folder"});
	const std::string run_dir = earlierRun();
	ToolRun r;
	r.status = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY " + binPath("placerec-viewer") + " " + run_dir +
							  " --screenshot " + m_tmp.file("shot.png"),
						  r.output);
	expectRefused(r, {"no display to open the window on (DISPLAY is not set)", "xvfb-run"});
	EXPECT_FALSE(fs::exists(m_tmp.file("shot.png")));
}
