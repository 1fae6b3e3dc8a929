/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/core/format.h>
#include <placerec/bow/QuantisationOptions.h>
#include <placerec/bow/VocabularyTrainingOptions.h>
#include <placerec/config/AppConfig.h>
#include <placerec/config/FrameGroupingOptions.h>
#include <placerec/config/GpsOptions.h>
#include <placerec/config/LidarReadingOptions.h>
#include <placerec/config/StereoReadingOptions.h>
#include <placerec/eval/EvaluationOptions.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/fabmap/FabMapTrainingOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/pipeline/LoopDetectionOptions.h>
#include <placerec/verify/VerificationOptions.h>

#include <map>

#include "TestData.h"

using namespace placerec;
using placerec::test::TempDir;

namespace
{
/** Every field's exact value as text, to compare two structs field by field. */
class FieldValues : public OptionsVisitor
{
   public:
	std::map<std::string, std::string> values;
	void real(const char* k, double& v, double, double, const char*) override
	{
		values[k] = mrpt::format("%.17g", v);
	}
	void integer(const char* k, int& v, int, int, const char*) override { values[k] = std::to_string(v); }
	void flag(const char* k, bool& v, const char*) override { values[k] = v ? "1" : "0"; }
	void text(const char* k, std::string& v, const char*) override { values[k] = v; }
	void choice(const char* k, std::string& v, const std::vector<std::string>&, const char*) override
	{
		values[k] = v;
	}
};

/** Moves every field to another valid value, so a round trip that dropped a
 * field would show. Reals get awkward binary fractions. */
class Perturb : public OptionsVisitor
{
   public:
	void real(const char*, double& v, double min, double max, const char*) override
	{
		v = min + (max - min) * 0.3183098861837907;
	}
	void integer(const char*, int& v, int min, int max, const char*) override
	{
		v = (v == max) ? min : v + 1;
	}
	void flag(const char*, bool& v, const char*) override { v = !v; }
	void text(const char* k, std::string& v, const char*) override { v = std::string("label_") + k; }
	void choice(const char*, std::string& v, const std::vector<std::string>& allowed, const char*) override
	{
		// The last allowed value that differs from the current one.
		for (const std::string& a : allowed)
			if (v != a) v = a;
	}
};

template <class T>
std::map<std::string, std::string> valuesOf(T opts)
{
	FieldValues fv;
	opts.visitFields(fv);
	return fv.values;
}
}  // namespace

template <class T>
class OptionsRoundTrip : public ::testing::Test
{
};
using AllOptions =
	::testing::Types<FrameGroupingOptions, LidarReadingOptions, StereoReadingOptions, GpsOptions, FabMapOptions,
					 FabMapTrainingOptions, VdLsdOptions, VocabularyTrainingOptions, SiftOptions,
					 QuantisationOptions, VerificationOptions, LoopDetectionOptions, EvaluationOptions>;
TYPED_TEST_SUITE(OptionsRoundTrip, AllOptions);

TYPED_TEST(OptionsRoundTrip, SaveThenLoadGivesEveryFieldBackExactly)
{
	TypeParam original;
	Perturb perturb;
	original.visitFields(perturb);
	ASSERT_NE(valuesOf(original), valuesOf(TypeParam{})) << "perturbation changed nothing";

	mrpt::config::CConfigFileMemory mem;
	original.save(mem);
	TypeParam loaded;
	loaded.load(mem);
	EXPECT_EQ(valuesOf(loaded), valuesOf(original));
}

TYPED_TEST(OptionsRoundTrip, RoundTripThroughAnIniFileOnDisk)
{
	TypeParam original;
	Perturb perturb;
	original.visitFields(perturb);
	TempDir dir;
	const std::string path = dir.file("opts.ini");
	{
		mrpt::config::CConfigFile f(path);
		original.save(f);
	}  // written on destruction
	mrpt::config::CConfigFile f(path);
	TypeParam loaded;
	loaded.load(f);
	EXPECT_EQ(valuesOf(loaded), valuesOf(original));
}

TYPED_TEST(OptionsRoundTrip, UnknownKeyNamesFileSectionKeyAndValidKeys)
{
	TempDir dir;
	const std::string path = dir.file("bad.ini");
	placerec::test::writeFile(
		path, std::string("[") + TypeParam::kSection + "]\nno_such_key = 3\n");
	mrpt::config::CConfigFile f(path);
	TypeParam opts;
	try
	{
		opts.load(f);
		FAIL() << "unknown key accepted";
	}
	catch (const OptionsError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(path), std::string::npos) << msg;
		EXPECT_NE(msg.find(TypeParam::kSection), std::string::npos) << msg;
		EXPECT_NE(msg.find("no_such_key"), std::string::npos) << msg;
		for (const auto& key : opts.validKeys()) EXPECT_NE(msg.find(key), std::string::npos) << msg;
	}
}

TEST(Options, OutOfRangeValueIsAnErrorNamingTheKeyAndRange)
{
	mrpt::config::CConfigFileMemory mem("[frame_grouping]\nmax_time_difference_s = 11\n");
	FrameGroupingOptions o;
	try
	{
		o.load(mem);
		FAIL();
	}
	catch (const OptionsError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find("[frame_grouping]"), std::string::npos) << msg;
		EXPECT_NE(msg.find("max_time_difference_s"), std::string::npos) << msg;
		EXPECT_NE(msg.find("out of range [0, 10]"), std::string::npos) << msg;
	}
	EXPECT_DOUBLE_EQ(o.max_time_difference_s, 0.05) << "a failed load must not change the options";
}

TEST(Options, MalformedValuesAreErrors)
{
	auto fails = [](const std::string& ini, auto opts) {
		mrpt::config::CConfigFileMemory mem(ini);
		try
		{
			opts.load(mem);
		}
		catch (const OptionsError&)
		{
			return true;
		}
		return false;
	};
	EXPECT_TRUE(fails("[lidar_reading]\nmin_range_m = 1.0m\n", LidarReadingOptions{}));
	EXPECT_TRUE(fails("[lidar_reading]\ndefault_lidar_model = VLP32\n", LidarReadingOptions{}));
	EXPECT_TRUE(fails("[stereo_reading]\nto_grayscale = maybe\n", StereoReadingOptions{}));
	EXPECT_TRUE(fails("[gps]\nmin_fix_quality = 2.5\n", GpsOptions{}));
	EXPECT_TRUE(fails("[gps]\nmin_fix_quality = 10\n", GpsOptions{}));
	EXPECT_FALSE(fails("[gps]\nmin_fix_quality = 4\n", GpsOptions{}));
}

TEST(Options, AbsentKeysKeepDefaults)
{
	mrpt::config::CConfigFileMemory mem("[lidar_reading]\nmax_range_m = 80\n");
	LidarReadingOptions o;
	o.load(mem);
	EXPECT_DOUBLE_EQ(o.max_range_m, 80.0);
	EXPECT_DOUBLE_EQ(o.min_range_m, 1.0);
	EXPECT_EQ(o.default_lidar_model, "VLP16");
}

TEST(Options, ShippedConfigLoadsAndStatesTheBuiltInDefaults)
{
	const std::string path = std::string(PLACEREC_SOURCE_DIR) + "/config-ini/placerec.ini";
	const auto cfg = openAppConfig(path);
	FrameGroupingOptions g;
	LidarReadingOptions l;
	StereoReadingOptions s;
	GpsOptions p;
	FabMapOptions f;
	FabMapTrainingOptions t;
	VdLsdOptions v;
	VocabularyTrainingOptions w;
	SiftOptions x;
	QuantisationOptions qo;
	VerificationOptions vo;
	LoopDetectionOptions lo;
	EvaluationOptions eo;
	vo.load(*cfg);
	lo.load(*cfg);
	eo.load(*cfg);
	g.load(*cfg);
	l.load(*cfg);
	s.load(*cfg);
	p.load(*cfg);
	f.load(*cfg);
	t.load(*cfg);
	v.load(*cfg);
	w.load(*cfg);
	x.load(*cfg);
	qo.load(*cfg);
	EXPECT_EQ(valuesOf(x), valuesOf(SiftOptions{}));
	EXPECT_EQ(valuesOf(qo), valuesOf(QuantisationOptions{}));
	EXPECT_EQ(valuesOf(v), valuesOf(VdLsdOptions{}));
	EXPECT_EQ(valuesOf(w), valuesOf(VocabularyTrainingOptions{}));
	EXPECT_EQ(valuesOf(g), valuesOf(FrameGroupingOptions{}));
	EXPECT_EQ(valuesOf(l), valuesOf(LidarReadingOptions{}));
	EXPECT_EQ(valuesOf(s), valuesOf(StereoReadingOptions{}));
	EXPECT_EQ(valuesOf(p), valuesOf(GpsOptions{}));
	EXPECT_EQ(valuesOf(f), valuesOf(FabMapOptions{}));
	EXPECT_EQ(valuesOf(t), valuesOf(FabMapTrainingOptions{}));
	EXPECT_EQ(valuesOf(vo), valuesOf(VerificationOptions{}));
	EXPECT_EQ(valuesOf(lo), valuesOf(LoopDetectionOptions{}));
	EXPECT_EQ(valuesOf(eo), valuesOf(EvaluationOptions{}));
	// Every section and every key of every struct appears in the shipped file.
	std::vector<std::string> sections;
	cfg->getAllSections(sections);
	for (const auto& sec : projectConfigSections())
		EXPECT_NE(std::find(sections.begin(), sections.end(), sec), sections.end()) << sec;
	for (const auto& [section, keys] :
		 std::vector<std::pair<std::string, std::vector<std::string>>>{
			 {"frame_grouping", g.validKeys()},
			 {"lidar_reading", l.validKeys()},
			 {"stereo_reading", s.validKeys()},
			 {"gps", p.validKeys()},
			 {"fabmap", f.validKeys()},
			 {"fabmap_training", t.validKeys()},
			 {"vdlsd", v.validKeys()},
			 {"vocabulary_training", w.validKeys()},
			 {"sift", x.validKeys()},
			 {"quantisation", qo.validKeys()},
			 {"verification", vo.validKeys()},
			 {"loop_detection", lo.validKeys()},
			 {"evaluation", eo.validKeys()}})
	{
		std::vector<std::string> present;
		cfg->getAllKeys(section, present);
		for (const auto& k : keys)
			EXPECT_NE(std::find(present.begin(), present.end(), k), present.end())
				<< section << "." << k << " missing from " << path;
	}
}

TEST(Options, UnknownSectionIsAnErrorListingValidSections)
{
	TempDir dir;
	const std::string path = dir.file("app.ini");
	placerec::test::writeFile(path, "[frame_grouping]\n[lidar_readin]\nmin_range_m = 2\n");
	try
	{
		openAppConfig(path, {"frame_grouping", "lidar_reading"});
		FAIL();
	}
	catch (const OptionsError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find(path), std::string::npos);
		EXPECT_NE(msg.find("[lidar_readin]"), std::string::npos);
		EXPECT_NE(msg.find("lidar_reading"), std::string::npos);
	}
	EXPECT_THROW(openAppConfig(dir.file("missing.ini"), {}), OptionsError);
}

TEST(Options, MalformedLinesAreErrorsNamingFileLineAndProblem)
{
	TempDir dir;
	struct Case
	{
		std::string text, message;
		int line;
	};
	const Case cases[] = {
		{"[frame_grouping]\nmax_time_difference_s = 0.1\n[fabmap\nloop_probability_threshold = 0.9\n",
		 "section header without its closing ']'", 3},
		{"[frame_grouping] lidar\n", "text after the section header", 1},
		{"[]\n", "empty section name", 1},
		{"[frame_grouping]\nmax_time_difference_s 0.1\n", "neither a [section] header nor 'key = value'", 2},
		{"[frame_grouping]\n= 0.1\n", "a value without a key", 2},
		{"max_time_difference_s = 0.1\n[frame_grouping]\n", "key 'max_time_difference_s' before any [section]", 1},
		{"[frame_grouping]\nmax_time_difference_s = 0.1\n\n# twice\nmax_time_difference_s = 0.2\n",
		 "key 'max_time_difference_s' set twice in [frame_grouping] (first on line 2)", 5},
	};
	for (const Case& c : cases)
	{
		const std::string path = dir.file("bad.ini");
		placerec::test::writeFile(path, c.text);
		try
		{
			openAppConfig(path);
			ADD_FAILURE() << "accepted:\n" << c.text;
		}
		catch (const OptionsError& e)
		{
			const std::string msg = e.what();
			EXPECT_NE(msg.find(path + ":" + std::to_string(c.line) + ": "), std::string::npos) << msg;
			EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
		}
	}
	// Comments, directives and a comment after a header are fine; the same
	// key in two sections is two keys.
	const std::string path = dir.file("good.ini");
	placerec::test::writeFile(path,
							  "# c\n; c\n// c\n[frame_grouping]  # grouping\nlidar_sensor_label =\n"
							  "[lidar_reading]\nmin_range_m = 2\n[stereo_reading]\n");
	EXPECT_NO_THROW(openAppConfig(path));
}

TEST(Options, RangesPrintTheirLimitsAsWritten)
{
	mrpt::config::CConfigFileMemory mem("[fabmap]\nnew_place_prior = 0\n");
	FabMapOptions o;
	try
	{
		o.load(mem);
		FAIL();
	}
	catch (const OptionsError& e)
	{
		const std::string msg = e.what();
		EXPECT_NE(msg.find("out of range [1e-06, 0.999999]"), std::string::npos) << msg;
	}
}
