/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace placerec
{
/** A command-line mistake; the message says what is wrong and what to do. */
class UsageError : public std::runtime_error
{
   public:
	using std::runtime_error::runtime_error;
};

/** Parses `--name value`, `--name=value`, `--flag` and positional arguments
 * against a declared set of options, so that a misspelt option is an error
 * naming it instead of being silently ignored. */
class CommandLine
{
   public:
	/** `valued`: options that take a value; `flags`: options that do not. */
	CommandLine(
		const std::vector<std::string>& args, const std::set<std::string>& valued,
		const std::set<std::string>& flags);

	bool has(const std::string& name) const;
	std::string get(const std::string& name, const std::string& fallback = "") const;
	/** Throws UsageError when the option is absent. */
	std::string required(const std::string& name) const;
	double getDouble(const std::string& name, double fallback) const;
	/** A count, index or seed: decimal digits only (no sign, no fraction,
	 * no exponent), so `-3` or `2.5` is a UsageError naming the option
	 * rather than a wrapped or truncated number. */
	uint64_t getCount(const std::string& name, uint64_t fallback) const;
	const std::vector<std::string>& positional() const { return m_positional; }

   private:
	std::map<std::string, std::string> m_values;
	std::set<std::string> m_flags;
	std::vector<std::string> m_positional;
};

/** `text` as a count (decimal digits only, within 64 bits), or nothing. */
std::optional<uint64_t> parseCount(const std::string& text);

/** Splits "a,b,c" into its non-empty parts. */
std::vector<std::string> splitList(const std::string& text, char separator = ',');

}  // namespace placerec
