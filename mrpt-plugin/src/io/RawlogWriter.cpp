/* Multi-sensor place recognition (placerec). */
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>
#include <placerec/io/RawlogWriter.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace placerec
{
struct RawlogWriter::Impl
{
	explicit Impl(const std::string& path) : file(path) {}
	AtomicOutputFile file;
	mrpt::io::CFileGZOutputStream out;
};

std::string rawlogStem(const std::string& rawlog_path)
{
	const std::string ext = mrpt::system::extractFileExtension(rawlog_path);
	return ext.empty() ? rawlog_path
					   : rawlog_path.substr(0, rawlog_path.size() - ext.size() - 1);
}

std::string imagesDirectoryFor(const std::string& rawlog_path)
{
	return rawlogStem(rawlog_path) + "_Images";
}

RawlogWriter::RawlogWriter(const std::string& path, int compression_level)
	: m_impl(std::make_unique<Impl>(path)), m_path(path)
{
	if (!m_impl->out.open(m_impl->file.temporaryPath(), compression_level))
		throw std::runtime_error(path + ": cannot create the rawlog file");
}

RawlogWriter::~RawlogWriter() = default;

void RawlogWriter::write(const mrpt::serialization::CSerializable& object)
{
	auto ar = mrpt::serialization::archiveFrom(m_impl->out);
	ar << object;
	m_written++;
}

void RawlogWriter::close()
{
	// MRPT's close() drops gzclose()'s result, so a final flush that failed
	// (a full disk) would pass unseen. gzip's trailer ends with the
	// uncompressed size modulo 2^32: a file that does not end with it was not
	// written whole.
	const uint64_t uncompressed = m_impl->out.getPosition();
	m_impl->out.close();
	const std::string& tmp = m_impl->file.temporaryPath();
	std::ifstream f(tmp, std::ios::binary | std::ios::ate);
	const std::streamoff size = f ? std::streamoff(f.tellg()) : 0;
	uint8_t trailer[4] = {0, 0, 0, 0};
	if (size >= 18) f.seekg(size - 4).read(reinterpret_cast<char*>(trailer), 4);
	const uint32_t isize = uint32_t(trailer[0]) | uint32_t(trailer[1]) << 8 | uint32_t(trailer[2]) << 16 |
						   uint32_t(trailer[3]) << 24;
	if (!f || size < 18 || isize != uint32_t(uncompressed & 0xffffffffu))
		throw std::runtime_error(m_path + ": write failed (the compressed rawlog does not end whole: a full disk?)");
	m_impl->file.commit();
}

std::string RawlogWriter::imagesDirectory() const
{
	const std::string dir = imagesDirectoryFor(m_path);
	if (!mrpt::system::directoryExists(dir) && !mrpt::system::createDirectory(dir))
		throw std::runtime_error(dir + ": cannot create the images folder");
	return dir;
}

}  // namespace placerec
