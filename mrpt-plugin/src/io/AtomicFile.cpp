/* Multi-sensor place recognition (placerec). */
#include <placerec/io/AtomicFile.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace placerec
{
AtomicOutputFile::AtomicOutputFile(std::string final_path)
	: m_final_path(std::move(final_path))
{
	// The process id keeps two concurrent writers of the same output apart;
	// the temporary stays in the same directory so rename() is atomic.
	m_tmp_path = m_final_path + ".tmp" + std::to_string(::getpid());
}

AtomicOutputFile::~AtomicOutputFile()
{
	if (!m_committed) std::remove(m_tmp_path.c_str());
}

void AtomicOutputFile::commit()
{
	if (std::rename(m_tmp_path.c_str(), m_final_path.c_str()) != 0)
		throw std::runtime_error(
			m_final_path + ": cannot rename the completed temporary file " +
			m_tmp_path + " onto it");
	m_committed = true;
}

void writeTextFileAtomically(
	const std::string& path, const std::function<void(std::ostream&)>& write)
{
	AtomicOutputFile out(path);
	{
		std::ofstream f(out.temporaryPath());
		if (!f) throw std::runtime_error(path + ": cannot open for writing");
		write(f);
		f.flush();
		if (!f) throwWriteFailed(path);
	}
	out.commit();
}

std::string folderWriteFailure(const std::string& dir)
{
	const std::string probe = dir + "/.placerec-write-test";
	errno = 0;
	bool written;
	{
		std::ofstream f(probe);
		written = f && (f << "x") && f.flush();
	}
	const int error = errno;
	std::remove(probe.c_str());
	if (written) return "";
	return error ? std::strerror(error) : "cannot write a file there";
}

void throwWriteFailed(const std::string& path)
{
	const int error = errno;
	throw std::runtime_error(path + ": write failed" + (error ? std::string(" (") + std::strerror(error) + ")" : ""));
}

}  // namespace placerec
