/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <placerec/app/CommandLine.h>

using namespace placerec;

TEST(CommandLine, ParsesValuesFlagsAndPositionals)
{
	const CommandLine cl({"--out", "x.rawlog", "--rate=5", "a.bin", "--quiet", "b.pcd"}, {"out", "rate"}, {"quiet"});
	EXPECT_EQ(cl.get("out"), "x.rawlog");
	EXPECT_DOUBLE_EQ(cl.getDouble("rate", 1), 5.0);
	EXPECT_TRUE(cl.has("quiet"));
	EXPECT_FALSE(cl.has("rate2"));
	EXPECT_EQ(cl.positional(), (std::vector<std::string>{"a.bin", "b.pcd"}));
	EXPECT_EQ(cl.get("missing", "dflt"), "dflt");
}

TEST(CommandLine, MistakesAreUsageErrors)
{
	EXPECT_THROW(CommandLine({"--ot", "x"}, {"out"}, {}), UsageError);
	EXPECT_THROW(CommandLine({"--out"}, {"out"}, {}), UsageError);
	EXPECT_THROW(CommandLine({"--quiet=1"}, {}, {"quiet"}), UsageError);
	EXPECT_THROW(CommandLine({}, {"out"}, {}).required("out"), UsageError);
	EXPECT_THROW(CommandLine({"--rate", "fast"}, {"rate"}, {}).getDouble("rate", 1), UsageError);
	try
	{
		CommandLine({"--ot", "x"}, {"out", "rate"}, {});
	}
	catch (const UsageError& e)
	{
		EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << "lists valid options";
	}
	EXPECT_EQ(splitList("94,95,,198"), (std::vector<std::string>{"94", "95", "198"}));
}

TEST(CommandLine, CountsAreDigitsOnly)
{
	EXPECT_EQ(parseCount("0"), 0u);
	EXPECT_EQ(parseCount("007"), 7u);
	EXPECT_EQ(parseCount("18446744073709551615"), UINT64_MAX);
	for (const char* bad : {"", "-3", "+3", "2.5", "1e3", " 4", "4 ", "0x10", "18446744073709551616", "99999999999999999999"})
		EXPECT_FALSE(parseCount(bad)) << "'" << bad << "'";
	EXPECT_EQ(CommandLine({"--max-frames", "12"}, {"max-frames"}, {}).getCount("max-frames", 0), 12u);
	EXPECT_EQ(CommandLine({}, {"max-frames"}, {}).getCount("max-frames", 5), 5u);
	EXPECT_THROW(CommandLine({"--max-frames", "2.5"}, {"max-frames"}, {}).getCount("max-frames", 0), UsageError);
	EXPECT_THROW(CommandLine({"--max-frames", "-1"}, {"max-frames"}, {}).getCount("max-frames", 0), UsageError);
}
