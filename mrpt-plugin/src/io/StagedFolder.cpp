/* Multi-sensor place recognition (placerec). */
#include <placerec/io/AtomicFile.h>
#include <placerec/io/StagedFolder.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace fs = std::filesystem;

namespace placerec
{
namespace
{
constexpr const char* kStagingPrefix = ".placerec-staging-";

/** Staging folders of runs whose process no longer exists. */
void removeAbandonedStaging(const std::string& dir)
{
	std::error_code ec;
	for (const auto& e : fs::directory_iterator(dir, ec))
	{
		const std::string name = e.path().filename().string();
		if (name.rfind(kStagingPrefix, 0) != 0) continue;
		char* end = nullptr;
		const long pid = std::strtol(name.c_str() + std::strlen(kStagingPrefix), &end, 10);
		if (*end != '\0' || pid <= 0) continue;
		if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;	 // alive, or not ours to judge
		std::error_code ignored;
		fs::remove_all(e.path(), ignored);
	}
}
}  // namespace

StagedFolder::StagedFolder(std::string dir) : m_dir(std::move(dir))
{
	std::error_code ec;
	fs::create_directories(m_dir, ec);
	if (ec) throw std::runtime_error(m_dir + ": output folder cannot be created (" + ec.message() + ")");
	removeAbandonedStaging(m_dir);
	m_staging = m_dir + "/" + kStagingPrefix + std::to_string(::getpid());
	fs::remove_all(m_staging, ec);
	fs::create_directory(m_staging, ec);
	const std::string why = ec ? ec.message() : folderWriteFailure(m_staging);
	if (!why.empty())
	{
		fs::remove_all(m_staging, ec);
		throw std::runtime_error(m_dir + ": output folder cannot be written (" + why + ")");
	}
}

StagedFolder::~StagedFolder()
{
	if (m_committed) return;
	std::error_code ignored;
	fs::remove_all(m_staging, ignored);
}

std::string StagedFolder::file(const std::string& name) const { return m_staging + "/" + name; }

void StagedFolder::removeOnCommit(const std::string& name) { m_stale.insert(name); }

void StagedFolder::commit()
{
	std::vector<std::string> staged;
	for (const auto& e : fs::directory_iterator(m_staging))
		if (e.is_regular_file()) staged.push_back(e.path().filename().string());
	for (const auto& name : staged)
	{
		const std::string from = file(name), to = m_dir + "/" + name;
		if (std::rename(from.c_str(), to.c_str()) != 0)
			throw std::runtime_error(to + ": cannot move the completed output " + from + " onto it (" +
									 std::strerror(errno) + ")");
		m_stale.erase(name);
	}
	std::error_code ignored;
	for (const auto& name : m_stale) fs::remove(m_dir + "/" + name, ignored);
	fs::remove_all(m_staging, ignored);
	m_committed = true;
}

std::string withoutStagingFolder(std::string text)
{
	const std::string marker = std::string("/") + kStagingPrefix;
	for (size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at))
	{
		size_t end = at + marker.size();
		while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) end++;
		if (end == at + marker.size()) // not a staging folder's name after all
		{
			at = end;
			continue;
		}
		text.erase(at, end - at);
	}
	return text;
}

}  // namespace placerec
