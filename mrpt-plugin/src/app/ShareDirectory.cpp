/* Multi-sensor place recognition (placerec). */
#include <placerec/app/ShareDirectory.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace placerec
{
std::string shareDirectory()
{
	if (const char* env = std::getenv("PLACEREC_SHARE_DIR"); env && *env) return env;
	std::error_code ec;
	const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
	if (ec) return "share/placerec";
	return (exe.parent_path().parent_path() / "share" / "placerec").string();
}

std::string defaultConfigPath() { return shareDirectory() + "/config-ini/placerec.ini"; }

std::string defaultModelPath() { return shareDirectory() + "/model/model.ini"; }

std::string jsonEscape(const std::string& s)
{
	std::string out;
	for (const char c : s)
	{
		switch (c)
		{
			case '"': out += "\\\""; break;
			case '\\': out += "\\\\"; break;
			case '\n': out += "\\n"; break;
			case '\t': out += "\\t"; break;
			default:
				if (static_cast<unsigned char>(c) < 0x20)
				{
					char buf[8];
					std::snprintf(buf, sizeof(buf), "\\u%04x", c);
					out += buf;
				}
				else
					out += c;
		}
	}
	return out;
}

}  // namespace placerec
