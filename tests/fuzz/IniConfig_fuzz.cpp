/* Multi-sensor place recognition (placerec). */
// The project's INI configuration: the strict opening (syntax, sections)
// and every options struct loading its section, as each tool does.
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
#include <placerec/slam/PoseGraphOptions.h>
#include <placerec/verify/VerificationOptions.h>

#include "FuzzFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	using namespace placerec;
	fuzz::readRefusingCleanly(data, size, "placerec.ini", [](const std::string& p) {
		const auto cfg = openAppConfig(p);
		// Each struct on its own: one bad section must not hide another's bug.
		auto load = [&](auto options) {
			try
			{
				options.load(*cfg);
			}
			catch (const std::exception&)
			{
			}
		};
		load(FrameGroupingOptions{});
		load(LidarReadingOptions{});
		load(StereoReadingOptions{});
		load(GpsOptions{});
		load(FabMapOptions{});
		load(FabMapTrainingOptions{});
		load(VdLsdOptions{});
		load(VocabularyTrainingOptions{});
		load(SiftOptions{});
		load(QuantisationOptions{});
		load(VerificationOptions{});
		load(LoopDetectionOptions{});
		load(PoseGraphOptions{});
		load(EvaluationOptions{});
	});
	return 0;
}
