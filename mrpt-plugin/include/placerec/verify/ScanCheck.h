/* Multi-sensor place recognition (placerec). */
#pragma once

#include <optional>
#include <string>

namespace placerec
{
/** What registering the two scans of a loop made of its transform. */
enum class ScanCheck
{
	NotRun,		  ///< a frame lacks its scan, or the loop was rejected before
	Refined,	  ///< ICP converged near the transform with enough overlap
	NoOverlap,	  ///< the scans, or their structure above the road, overlap too little after ICP
	Disagrees,	  ///< ICP moved the transform beyond the correction limits
	Degenerate	  ///< the scans do not pin the transform down along some direction
};

/** As loops.csv spells it: not_run, refined, no_overlap, disagrees,
 * degenerate. */
const char* scanCheckName(ScanCheck c);
std::optional<ScanCheck> parseScanCheck(const std::string& name);

}  // namespace placerec
