/* Multi-sensor place recognition (placerec). */
// A placerec-detect run folder as placerec-eval and the viewer read it:
// the input is frames.csv, loops.csv, candidates.csv and report.json, one
// after the other, each part ended by a line "@@@".
#include <placerec/eval/RunFolder.h>

#include <filesystem>

#include "FuzzFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	namespace fs = std::filesystem;
	const fs::path dir = placerec::fuzz::scratchPath("run");
	fs::create_directories(dir);
	const std::string input(reinterpret_cast<const char*>(data), size);
	const char* names[] = {"frames.csv", "loops.csv", "candidates.csv", "report.json"};
	size_t from = 0;
	for (const char* name : names)
	{
		fs::remove(dir / name);
		if (from > input.size()) continue;
		const size_t cut = input.find("\n@@@\n", from);
		const std::string part = input.substr(from, cut == std::string::npos ? std::string::npos : cut + 1 - from);
		placerec::fuzz::writeInput(
			(dir / name).string(), reinterpret_cast<const uint8_t*>(part.data()), part.size());
		from = cut == std::string::npos ? input.size() + 1 : cut + 5;
	}
	try
	{
		(void)placerec::readRunFolder(dir.string());
	}
	catch (const std::exception&)
	{
	}
	return 0;
}
