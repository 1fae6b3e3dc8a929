/* Multi-sensor place recognition (placerec). */
#pragma once
// Private to the library: a count in a file header (PCD, PLY).

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

namespace placerec
{
/** `token` as a count: decimal digits only (no sign, no fraction, no
 * exponent), at most `most`; nullopt otherwise. */
inline std::optional<uint64_t> decimalCount(const std::string& token, uint64_t most)
{
	if (token.empty() || token.size() > 19 ||
	    !std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; }))
		return std::nullopt;
	const uint64_t v = std::stoull(token);
	if (v > most) return std::nullopt;
	return v;
}

}  // namespace placerec
