/* Multi-sensor place recognition (placerec). */
#include <placerec/verify/ScanCheck.h>

namespace placerec
{
const char* scanCheckName(ScanCheck c)
{
	switch (c)
	{
		case ScanCheck::NotRun: return "not_run";
		case ScanCheck::Refined: return "refined";
		case ScanCheck::NoOverlap: return "no_overlap";
		case ScanCheck::Disagrees: return "disagrees";
		case ScanCheck::Degenerate: return "degenerate";
	}
	return "?";
}

std::optional<ScanCheck> parseScanCheck(const std::string& name)
{
	for (ScanCheck c :
		 {ScanCheck::NotRun, ScanCheck::Refined, ScanCheck::NoOverlap, ScanCheck::Disagrees, ScanCheck::Degenerate})
		if (name == scanCheckName(c)) return c;
	return std::nullopt;
}

}  // namespace placerec
