/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/StagedFolder.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;
namespace fs = std::filesystem;

namespace
{
std::map<std::string, std::string> contents(const std::string& dir)
{
	std::map<std::string, std::string> files;
	for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = readFile(e.path().string());
	return files;
}
}  // namespace

TEST(StagedFolder, CommitMovesEveryStagedFileInAndRemovesTheStaleOnes)
{
	TempDir dir;
	writeFile(dir.file("frames.csv"), "earlier frames\n");
	writeFile(dir.file("notes.txt"), "the user's own file\n");
	writeFile(dir.file("gps_enu.txt"), "earlier GPS\n");
	writeFile(dir.file("odometry.txt"), "earlier odometry\n");
	{
		StagedFolder stage(dir.path());
		writeFile(stage.file("frames.csv"), "new frames\n");
		writeFile(stage.file("report.json"), "{}\n");
		writeFile(stage.file("odometry.txt"), "new odometry\n");
		stage.removeOnCommit("gps_enu.txt");	 // this run has no GPS
		stage.removeOnCommit("odometry.txt");	 // ... staged after all: kept
		EXPECT_EQ(readFile(dir.file("frames.csv")), "earlier frames\n") << "nothing moves before commit()";
		stage.commit();
	}
	const std::map<std::string, std::string> expected = {{"frames.csv", "new frames\n"},
														 {"notes.txt", "the user's own file\n"},
														 {"odometry.txt", "new odometry\n"},
														 {"report.json", "{}\n"}};
	EXPECT_EQ(contents(dir.path()), expected);
}

TEST(StagedFolder, ARunThatFailsBeforeCommitLeavesTheFolderAsItWas)
{
	TempDir dir;
	writeFile(dir.file("frames.csv"), "earlier frames\n");
	writeFile(dir.file("loops.csv"), "earlier loops\n");
	const auto before = contents(dir.path());
	try
	{
		StagedFolder stage(dir.path());
		writeFile(stage.file("frames.csv"), "new frames\n");
		stage.removeOnCommit("loops.csv");
		throw std::runtime_error("disk full");
	}
	catch (const std::runtime_error&)
	{
	}
	EXPECT_EQ(contents(dir.path()), before) << "no staging folder left, no file replaced or removed";
}

TEST(StagedFolder, CreatesTheFolderAndRefusesOneThatCannotBeByName)
{
	TempDir dir;
	{
		StagedFolder stage(dir.file("a/b"));
		EXPECT_TRUE(fs::is_directory(dir.file("a/b")));
		EXPECT_EQ(fs::path(stage.stagingDir()).parent_path().string(), dir.file("a/b"));
	}
	writeFile(dir.file("file"), "x");
	try
	{
		StagedFolder stage(dir.file("file/run"));
		FAIL() << "a folder inside a file";
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find(dir.file("file/run") + ": output folder cannot be created"),
				  std::string::npos)
			<< e.what();
	}
}

TEST(StagedFolder, AStagingFolderOfAKilledRunIsRemovedByTheNextRun)
{
	TempDir dir;
	const pid_t child = ::fork();
	ASSERT_GE(child, 0);
	if (child == 0) ::_exit(0);
	ASSERT_EQ(::waitpid(child, nullptr, 0), child);	// its pid names no process now
	const std::string abandoned = dir.file(".placerec-staging-" + std::to_string(child));
	const std::string alive = dir.file(".placerec-staging-" + std::to_string(::getppid()));
	fs::create_directories(abandoned);
	writeFile(abandoned + "/frames.csv", "half");
	fs::create_directories(alive);
	{
		StagedFolder stage(dir.path());
		EXPECT_FALSE(fs::exists(abandoned));
		EXPECT_TRUE(fs::exists(alive)) << "a running process's staging folder is its own";
	}
}

TEST(StagedFolder, MessagesNameTheFinalFileNotItsStagingCopy)
{
	EXPECT_EQ(withoutStagingFolder("run/.placerec-staging-4711/trajectory.png: write failed (No space left on device)"),
			  "run/trajectory.png: write failed (No space left on device)");
	EXPECT_EQ(withoutStagingFolder("a/.placerec-staging-1/x and b/.placerec-staging-22/y"), "a/x and b/y");
	EXPECT_EQ(withoutStagingFolder("a/.placerec-staging-notes/x"), "a/.placerec-staging-notes/x");
	EXPECT_EQ(withoutStagingFolder("no path here"), "no path here");
}
