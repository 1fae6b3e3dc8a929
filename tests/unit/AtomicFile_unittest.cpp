/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/io/AtomicFile.h>

#include <filesystem>
#include <ostream>

#include "TestData.h"

using namespace placerec;
using namespace placerec::test;

TEST(AtomicFile, CommittedContentReplacesTheOldFile)
{
	TempDir dir;
	const std::string path = dir.file("out.txt");
	writeFile(path, "old\n");
	writeTextFileAtomically(path, [](std::ostream& o) { o << "new\n"; });
	EXPECT_EQ(readFile(path), "new\n");
	EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(AtomicFile, AFailingWriterKeepsWhatWasThere)
{
	TempDir dir;
	const std::string path = dir.file("out.txt");
	writeFile(path, "good result\n");
	EXPECT_THROW(
		writeTextFileAtomically(path, [](std::ostream& o) {
			o << "half of a new res";
			throw std::runtime_error("writer failed");
		}),
		std::runtime_error);
	EXPECT_EQ(readFile(path), "good result\n");
	EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1)
		<< "temporary file removed";
}

TEST(AtomicFile, UnwritableDestinationIsAnErrorNamingIt)
{
	try
	{
		writeTextFileAtomically("/nonexistent-dir/out.txt", [](std::ostream&) {});
		FAIL();
	}
	catch (const std::runtime_error& e)
	{
		EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/out.txt"), std::string::npos);
	}
}
