/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/config/CConfigFile.h>

#include <memory>
#include <string>
#include <vector>

namespace placerec
{
/** Every section the project's options structs use. One INI file can
 * configure all the tools; each loads the sections it needs. */
const std::vector<std::string>& projectConfigSections();

/** Opens an application's INI file strictly: the file must exist, be
 * well formed line by line (checkIniSyntax) and hold only the sections the
 * application knows (`valid_sections`); a misspelt
 * section is an OptionsError naming the file and listing the valid ones.
 * Every project section present is then loaded once, so that a bad key or
 * value anywhere in the file is an error for every tool, not only for the
 * tools that read that section. Each options struct then loads its own
 * section with `load()`. */
std::unique_ptr<mrpt::config::CConfigFile> openAppConfig(
	const std::string& path, const std::vector<std::string>& valid_sections = projectConfigSections());

}  // namespace placerec
