/* Multi-sensor place recognition (placerec). */
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>
#include <placerec/io/RawlogWriter.h>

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
	m_impl->out.close();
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
