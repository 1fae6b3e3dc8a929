/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <string>

namespace placerec
{
/** FNV-1a, 64 bit: detects corruption, not tampering. */
uint64_t fnv1a64(const void* data, size_t n, uint64_t seed = 1469598103934665603ull);

/** The project's binary artefacts (vocabularies, FAB-MAP models) share one
 * container: 8 magic bytes, a format version (uint32), the payload size
 * (uint64) and its checksum (uint64), then the payload; written atomically.
 * `what` names the artefact in error messages ("vocabulary"). */
void writeChecksummedFile(
	const std::string& path, const char (&magic)[8], uint32_t version, const std::string& payload);

/** The payload. Throws InputError naming the file when it is missing, not
 * of this kind (magic), of another version, truncated or corrupt. */
std::string readChecksummedFile(
	const std::string& path, const char (&magic)[8], uint32_t version, const std::string& what);

}  // namespace placerec
