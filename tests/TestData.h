/* Multi-sensor place recognition (placerec). */
#pragma once

#include <functional>
#include <string>

namespace placerec::test
{
/** A file under tests/data. */
std::string dataPath(const std::string& relative);
/** A file of Debian's mrpt-common datasets. */
std::string mrptDataset(const std::string& name);
/** An executable of build/bin. */
std::string binPath(const std::string& name);

/** A fresh directory under /tmp, removed with everything in it. */
class TempDir
{
   public:
	TempDir();
	~TempDir();
	TempDir(const TempDir&) = delete;
	TempDir& operator=(const TempDir&) = delete;
	const std::string& path() const { return m_path; }
	std::string file(const std::string& name) const { return m_path + "/" + name; }

   private:
	std::string m_path;
};

std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& content);

/** The message of the InputError `f` throws, or "(no InputError)". */
std::string inputErrorMessage(const std::function<void()>& f);

/** Runs a shell command; returns its exit status and its stdout+stderr. */
int runCommand(const std::string& command, std::string& output);

}  // namespace placerec::test
