/* Multi-sensor place recognition (placerec). */
#include <placerec/config/IniSyntax.h>
#include <placerec/config/OptionsBase.h>

#include <fstream>
#include <map>

namespace placerec
{
std::string trimmed(const std::string& s)
{
	const auto b = s.find_first_not_of(" \t\r\n");
	if (b == std::string::npos) return {};
	const auto e = s.find_last_not_of(" \t\r\n");
	return s.substr(b, e - b + 1);
}

namespace
{
bool isComment(const std::string& s) { return s[0] == '#' || s[0] == ';' || s.rfind("//", 0) == 0; }
}  // namespace

void checkIniSyntax(const std::string& path)
{
	std::ifstream in(path);
	if (!in) throw OptionsError(path + ": cannot be read");
	std::string section;
	bool in_section = false;
	// Key -> the line it was first set on, per section.
	std::map<std::string, std::map<std::string, size_t>> seen;
	std::string raw;
	for (size_t line = 1; std::getline(in, raw); line++)
	{
		const std::string s = trimmed(raw);
		if (s.empty() || isComment(s) || s[0] == '@') continue;
		auto fail = [&](const std::string& what) {
			throw OptionsError(path + ":" + std::to_string(line) + ": " + what + " (" + s + ")");
		};
		if (s[0] == '[')
		{
			const auto close = s.find(']');
			if (close == std::string::npos) fail("section header without its closing ']'");
			const std::string after = trimmed(s.substr(close + 1));
			if (!after.empty() && !isComment(after)) fail("text after the section header");
			section = trimmed(s.substr(1, close - 1));
			if (section.empty()) fail("empty section name");
			in_section = true;
			continue;
		}
		const auto eq = s.find('=');
		if (eq == std::string::npos) fail("neither a [section] header nor 'key = value'");
		const std::string key = trimmed(s.substr(0, eq));
		if (key.empty()) fail("a value without a key");
		if (!in_section) fail("key '" + key + "' before any [section]");
		const auto [it, added] = seen[section].emplace(key, line);
		if (!added)
			fail("key '" + key + "' set twice in [" + section + "] (first on line " + std::to_string(it->second) + ")");
	}
}

}  // namespace placerec
