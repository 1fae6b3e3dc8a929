/* Multi-sensor place recognition (placerec). */
#include <placerec/app/CommandLine.h>

#include <cstdlib>
#include <sstream>

namespace placerec
{
CommandLine::CommandLine(
	const std::vector<std::string>& args, const std::set<std::string>& valued,
	const std::set<std::string>& flags)
{
	for (size_t i = 0; i < args.size(); i++)
	{
		const std::string& a = args[i];
		if (a.rfind("--", 0) != 0 || a == "--")
		{
			m_positional.push_back(a);
			continue;
		}
		std::string name = a.substr(2), value;
		const auto eq = name.find('=');
		const bool inline_value = eq != std::string::npos;
		if (inline_value)
		{
			value = name.substr(eq + 1);
			name = name.substr(0, eq);
		}
		if (flags.count(name))
		{
			if (inline_value) throw UsageError("option --" + name + " takes no value");
			m_flags.insert(name);
		}
		else if (valued.count(name))
		{
			if (!inline_value)
			{
				if (i + 1 >= args.size())
					throw UsageError("option --" + name + " needs a value");
				value = args[++i];
			}
			m_values[name] = value;
		}
		else
		{
			std::string known;
			for (const auto& v : valued) known += " --" + v;
			for (const auto& f : flags) known += " --" + f;
			throw UsageError("unknown option --" + name + "; valid options:" + known);
		}
	}
}

bool CommandLine::has(const std::string& name) const
{
	return m_values.count(name) || m_flags.count(name);
}

std::string CommandLine::get(const std::string& name, const std::string& fallback) const
{
	const auto it = m_values.find(name);
	return it == m_values.end() ? fallback : it->second;
}

std::string CommandLine::required(const std::string& name) const
{
	const auto it = m_values.find(name);
	if (it == m_values.end()) throw UsageError("missing required option --" + name);
	return it->second;
}

std::optional<uint64_t> parseCount(const std::string& text)
{
	if (text.empty() || text.size() > 20) return std::nullopt;
	uint64_t v = 0;
	for (const char c : text)
	{
		if (c < '0' || c > '9') return std::nullopt;
		const uint64_t digit = uint64_t(c - '0');
		if (v > (UINT64_MAX - digit) / 10) return std::nullopt;
		v = v * 10 + digit;
	}
	return v;
}

uint64_t CommandLine::getCount(const std::string& name, uint64_t fallback) const
{
	const auto it = m_values.find(name);
	if (it == m_values.end()) return fallback;
	const auto v = parseCount(it->second);
	if (!v) throw UsageError("option --" + name + " expects a whole number of 0 or more, got '" + it->second + "'");
	return *v;
}

double CommandLine::getDouble(const std::string& name, double fallback) const
{
	const auto it = m_values.find(name);
	if (it == m_values.end()) return fallback;
	char* end = nullptr;
	const double v = std::strtod(it->second.c_str(), &end);
	if (it->second.empty() || *end != '\0')
		throw UsageError("option --" + name + " expects a number, got '" + it->second + "'");
	return v;
}

std::vector<std::string> splitList(const std::string& text, char separator)
{
	std::vector<std::string> parts;
	std::stringstream ss(text);
	std::string part;
	while (std::getline(ss, part, separator))
		if (!part.empty()) parts.push_back(part);
	return parts;
}

}  // namespace placerec
