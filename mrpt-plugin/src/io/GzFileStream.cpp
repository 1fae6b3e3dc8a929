/* Multi-sensor place recognition (placerec). */
#include "GzFileStream.h"

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <filesystem>

namespace placerec
{
namespace
{
gzFile handle(void* f) { return static_cast<gzFile>(f); }
}  // namespace

GzFileStream::~GzFileStream()
{
	if (m_file) gzclose(handle(m_file));
}

bool GzFileStream::open(const std::string& path)
{
	std::error_code ec;
	const auto size = std::filesystem::file_size(path, ec);
	if (ec) return false;
	m_file = gzopen(path.c_str(), "rb");
	if (!m_file) return false;
	// Rawlog records run to megabytes: larger reads than zlib's 8 KB default.
	gzbuffer(handle(m_file), 1 << 17);
	m_file_size = size;
	return true;
}

size_t GzFileStream::Read(void* buf, size_t n)
{
	if (!m_file || m_error) return 0;
	size_t done = 0;
	while (done < n)
	{
		const unsigned want = unsigned(std::min<size_t>(n - done, INT_MAX));
		const int got = gzread(handle(m_file), static_cast<char*>(buf) + done, want);
		if (got < 0)
		{
			int code = 0;
			m_error = gzerror(handle(m_file), &code);
			break;
		}
		if (got == 0) break;  // the end of the data (a cut file ends here too)
		done += size_t(got);
	}
	m_position += done;
	return done;
}

uint64_t GzFileStream::compressedPosition() const
{
	if (!m_file) return 0;
	const z_off_t p = gzoffset(handle(m_file));
	return p < 0 ? 0 : uint64_t(p);
}

}  // namespace placerec
