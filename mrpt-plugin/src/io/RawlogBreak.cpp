/* Multi-sensor place recognition (placerec). */
#include <placerec/config/IniSyntax.h>
#include <placerec/io/RawlogBreak.h>

#include <algorithm>

namespace placerec
{
std::string RawlogBreak::describe() const
{
	const std::string where = "entry " + std::to_string(entry) + " (byte " + std::to_string(byte) +
		" of the uncompressed stream, after " + std::to_string(entry) + " whole records)";
	return (kind == RawlogBreakKind::Cut ? "truncated rawlog: it ends inside " : "corrupt rawlog at ") + where +
		(reason.empty() ? "" : ": " + reason);
}

std::string exceptionReason(const std::string& what)
{
	// MRPT: "==== MRPT exception ====\nMessage:  <reason>\nLocation: ...".
	const std::string tag = "Message:";
	const size_t m = what.find(tag);
	std::string line;
	if (m != std::string::npos)
		line = what.substr(m + tag.size(), what.find('\n', m) - (m + tag.size()));
	else
	{
		size_t start = 0;
		while (start < what.size())
		{
			const size_t end = std::min(what.find('\n', start), what.size());
			line = what.substr(start, end - start);
			if (!line.empty() && line.rfind("====", 0) != 0) break;
			line.clear();
			start = end + 1;
		}
	}
	return trimmed(line);
}

}  // namespace placerec
