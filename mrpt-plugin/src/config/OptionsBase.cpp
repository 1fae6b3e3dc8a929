/* Multi-sensor place recognition (placerec). */
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/format.h>
#include <placerec/config/IniSyntax.h>
#include <placerec/config/OptionsBase.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace placerec::options_detail
{
namespace
{
std::string joined(const std::vector<std::string>& v)
{
	std::string s;
	for (const auto& k : v) s += (s.empty() ? "" : ", ") + k;
	return s;
}

// Exact text for a double: the shortest text that reads back as the same
// double (1e-06, not 9.9999999999999995e-07; 10, not 1e+01); 17
// significant digits always do.
std::string exactText(double v)
{
	std::string best = mrpt::format("%.17g", v);
	for (int digits = 1; digits < 17; digits++)
	{
		const std::string t = mrpt::format("%.*g", digits, v);
		if (t.size() < best.size() && std::strtod(t.c_str(), nullptr) == v) best = t;
	}
	return best;
}

}  // namespace

std::string configSourceName(const mrpt::config::CConfigFileBase& c)
{
	if (const auto* f = dynamic_cast<const mrpt::config::CConfigFile*>(&c); f)
		return f->getAssociatedFile();
	return "<configuration in memory>";
}

std::vector<std::string> keysInSection(
	const mrpt::config::CConfigFileBase& c, const std::string& section)
{
	std::vector<std::string> keys;
	c.getAllKeys(section, keys);
	return keys;
}

void rejectUnknownKeys(
	const mrpt::config::CConfigFileBase& c, const std::string& section,
	const std::vector<std::string>& valid)
{
	for (const auto& key : keysInSection(c, section))
	{
		if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
		throw OptionsError(mrpt::format(
			"%s: section [%s]: unknown key '%s'; valid keys are: %s",
			configSourceName(c).c_str(), section.c_str(), key.c_str(),
			joined(valid).c_str()));
	}
}

// ----------------------------------------------------------------- Loader
bool Loader::raw(const char* key, std::string& out) const
{
	const auto keys = keysInSection(m_c, m_section);
	if (std::find(keys.begin(), keys.end(), key) == keys.end()) return false;
	out = trimmed(m_c.read_string(m_section, key, ""));
	return true;
}

void Loader::fail(const char* key, const std::string& what) const
{
	throw OptionsError(mrpt::format(
		"%s: section [%s], key '%s': %s", configSourceName(m_c).c_str(),
		m_section.c_str(), key, what.c_str()));
}

void Loader::real(
	const char* key, double& value, double min, double max, const char*)
{
	std::string s;
	if (!raw(key, s)) return;
	char* end = nullptr;
	errno = 0;
	const double v = std::strtod(s.c_str(), &end);
	if (s.empty() || *end != '\0' || errno == ERANGE)
		fail(key, "'" + s + "' is not a number");
	if (v < min || v > max)
		fail(
			key, mrpt::format(
					 "%s is out of range [%s, %s]", s.c_str(),
					 exactText(min).c_str(), exactText(max).c_str()));
	value = v;
}

void Loader::integer(const char* key, int& value, int min, int max, const char*)
{
	std::string s;
	if (!raw(key, s)) return;
	char* end = nullptr;
	errno = 0;
	const long v = std::strtol(s.c_str(), &end, 10);
	if (s.empty() || *end != '\0' || errno == ERANGE)
		fail(key, "'" + s + "' is not an integer");
	if (v < min || v > max)
		fail(key, mrpt::format("%ld is out of range [%d, %d]", v, min, max));
	value = static_cast<int>(v);
}

void Loader::flag(const char* key, bool& value, const char*)
{
	std::string s;
	if (!raw(key, s)) return;
	std::string l = s;
	std::transform(l.begin(), l.end(), l.begin(), ::tolower);
	if (l == "true" || l == "1" || l == "yes")
		value = true;
	else if (l == "false" || l == "0" || l == "no")
		value = false;
	else
		fail(key, "'" + s + "' is not a boolean (true/false)");
}

void Loader::text(const char* key, std::string& value, const char*)
{
	std::string s;
	if (raw(key, s)) value = s;
}

void Loader::choice(
	const char* key, std::string& value,
	const std::vector<std::string>& allowed, const char*)
{
	std::string s;
	if (!raw(key, s)) return;
	if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
		fail(key, "'" + s + "' is not one of: " + joined(allowed));
	value = s;
}

// ------------------------------------------------------------------ Saver
void Saver::real(
	const char* key, double& value, double min, double max, const char* doc)
{
	m_c.write(
		m_section, key, exactText(value), -1, -1,
		mrpt::format(
			"%s [%s, %s]", doc, exactText(min).c_str(), exactText(max).c_str()));
}

void Saver::integer(
	const char* key, int& value, int min, int max, const char* doc)
{
	m_c.write(
		m_section, key, std::to_string(value), -1, -1,
		mrpt::format("%s [%d, %d]", doc, min, max));
}

void Saver::flag(const char* key, bool& value, const char* doc)
{
	m_c.write(m_section, key, std::string(value ? "true" : "false"), -1, -1, doc);
}

void Saver::text(const char* key, std::string& value, const char* doc)
{
	m_c.write(m_section, key, value, -1, -1, doc);
}

void Saver::choice(
	const char* key, std::string& value,
	const std::vector<std::string>& allowed, const char* doc)
{
	m_c.write(
		m_section, key, value, -1, -1,
		std::string(doc) + " (one of: " + joined(allowed) + ")");
}

}  // namespace placerec::options_detail
