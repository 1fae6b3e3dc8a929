/* Multi-sensor place recognition (placerec). */
#include <mrpt/system/filesystem.h>
#include <placerec/config/AppConfig.h>
#include <placerec/bow/QuantisationOptions.h>
#include <placerec/bow/VocabularyTrainingOptions.h>
#include <placerec/config/FrameGroupingOptions.h>
#include <placerec/config/GpsOptions.h>
#include <placerec/config/IniSyntax.h>
#include <placerec/config/LidarReadingOptions.h>
#include <placerec/config/OptionsBase.h>
#include <placerec/config/StereoReadingOptions.h>
#include <placerec/eval/EvaluationOptions.h>
#include <placerec/fabmap/FabMapOptions.h>
#include <placerec/fabmap/FabMapTrainingOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/pipeline/LoopDetectionOptions.h>
#include <placerec/slam/PoseGraphOptions.h>
#include <placerec/verify/VerificationOptions.h>

#include <algorithm>

namespace placerec
{
const std::vector<std::string>& projectConfigSections()
{
	static const std::vector<std::string> sections = {
		FrameGroupingOptions::kSection, LidarReadingOptions::kSection, StereoReadingOptions::kSection,
		GpsOptions::kSection,			FabMapOptions::kSection,	   FabMapTrainingOptions::kSection,
		VdLsdOptions::kSection,			VocabularyTrainingOptions::kSection, SiftOptions::kSection,
		QuantisationOptions::kSection,	VerificationOptions::kSection, LoopDetectionOptions::kSection,
		PoseGraphOptions::kSection,		EvaluationOptions::kSection};
	return sections;
}

std::unique_ptr<mrpt::config::CConfigFile> openAppConfig(
	const std::string& path, const std::vector<std::string>& valid_sections)
{
	if (!mrpt::system::fileExists(path))
		throw OptionsError(path + ": configuration file does not exist");
	checkIniSyntax(path);
	auto cfg = std::make_unique<mrpt::config::CConfigFile>(path);
	std::vector<std::string> sections;
	cfg->getAllSections(sections);
	for (const auto& s : sections)
	{
		if (s.empty() ||
			std::find(valid_sections.begin(), valid_sections.end(), s) != valid_sections.end())
			continue;
		std::string valid;
		for (const auto& v : valid_sections) valid += (valid.empty() ? "" : ", ") + v;
		throw OptionsError(
			path + ": unknown section [" + s + "]; valid sections are: " + valid);
	}
	// Every project section the file holds is checked now, not only those
	// this tool reads: one file configures every tool, and a mistake in a
	// section another tool reads should not wait for that tool's run.
	auto check = [&](auto options) {
		if (std::find(sections.begin(), sections.end(), decltype(options)::kSection) != sections.end())
			options.load(*cfg);
	};
	check(FrameGroupingOptions{});
	check(LidarReadingOptions{});
	check(StereoReadingOptions{});
	check(GpsOptions{});
	check(FabMapOptions{});
	check(FabMapTrainingOptions{});
	check(VdLsdOptions{});
	check(VocabularyTrainingOptions{});
	check(SiftOptions{});
	check(QuantisationOptions{});
	check(VerificationOptions{});
	check(LoopDetectionOptions{});
	check(PoseGraphOptions{});
	check(EvaluationOptions{});
	return cfg;
}

}  // namespace placerec
