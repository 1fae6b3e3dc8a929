/* Multi-sensor place recognition (placerec). */
// Links MRPT only: the class must come from the plugin that
// mrpt::system::loadPluginModules() loads, as in stock MRPT tools.
#include <gtest/gtest.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CObservation.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/os.h>

#include <array>
#include <cstdio>
#include <string>

namespace
{
const char* kClassName = "placerec::CObservationAppearance";
}

TEST(Plugin, ClassIsUnknownUntilThePluginLoads)
{
	if (mrpt::rtti::findRegisteredClass(kClassName)) GTEST_SKIP() << "already loaded by another test";
	EXPECT_FALSE(mrpt::rtti::classFactory(kClassName));
}

TEST(Plugin, LoadPluginModulesRegistersTheProjectsClasses)
{
	std::string errors;
	ASSERT_TRUE(mrpt::system::loadPluginModules(PLACEREC_PLUGIN_PATH, errors)) << errors;
	auto obj = mrpt::rtti::classFactory(kClassName);
	ASSERT_TRUE(obj) << kClassName << " not registered by " << PLACEREC_PLUGIN_PATH;
	auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation>(obj);
	ASSERT_TRUE(obs) << "an MRPT observation, so rawlogs can carry it";

	// A round trip through MRPT's archive uses the class factory by name.
	obs->sensorLabel = "LIDAR_BOW";
	mrpt::io::CMemoryStream buf;
	auto ar = mrpt::serialization::archiveFrom(buf);
	ar << *obs;
	buf.Seek(0);
	auto back = std::dynamic_pointer_cast<mrpt::obs::CObservation>(ar.ReadObject());
	ASSERT_TRUE(back);
	EXPECT_EQ(std::string(back->GetRuntimeClass()->className), kClassName);
	EXPECT_EQ(back->sensorLabel, "LIDAR_BOW");
}
