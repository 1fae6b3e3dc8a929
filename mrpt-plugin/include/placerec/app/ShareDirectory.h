/* Multi-sensor place recognition (placerec). */
#pragma once

#include <string>

namespace placerec
{
/** The project's data folder (default configuration, sample drive): the
 * `share/placerec` folder beside the running executable's `bin/`, which the
 * build tree (build/bin, build/share/placerec) and an installed prefix lay
 * out alike. Overridden by the PLACEREC_SHARE_DIR environment variable. */
std::string shareDirectory();

/** The shipped configuration, share/placerec/config-ini/placerec.ini. */
std::string defaultConfigPath();

/** The bundled model's manifest, share/placerec/model/model.ini. */
std::string defaultModelPath();

/** Escapes a string for a JSON string literal (without the quotes). */
std::string jsonEscape(const std::string& s);

}  // namespace placerec
