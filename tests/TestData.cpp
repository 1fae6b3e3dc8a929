/* Multi-sensor place recognition (placerec). */
#include "TestData.h"

#include <placerec/io/InputError.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace placerec::test
{
std::string dataPath(const std::string& relative)
{
	return std::string(PLACEREC_TEST_DATA_DIR) + "/" + relative;
}

std::string mrptDataset(const std::string& name)
{
	return std::string(MRPT_DATASETS_DIR) + "/" + name;
}

std::string binPath(const std::string& name) { return std::string(PLACEREC_BIN_DIR) + "/" + name; }

TempDir::TempDir()
{
	std::string tmpl = (std::filesystem::temp_directory_path() / "placerec-test-XXXXXX").string();
	if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
	m_path = tmpl;
}

TempDir::~TempDir()
{
	std::error_code ec;
	std::filesystem::remove_all(m_path, ec);
}

std::string readFile(const std::string& path)
{
	std::ifstream f(path, std::ios::binary);
	std::stringstream ss;
	ss << f.rdbuf();
	return ss.str();
}

void writeFile(const std::string& path, const std::string& content)
{
	std::ofstream f(path, std::ios::binary);
	f << content;
}

std::string inputErrorMessage(const std::function<void()>& f)
{
	try
	{
		f();
	}
	catch (const InputError& e)
	{
		return e.what();
	}
	return "(no InputError)";
}

int runCommand(const std::string& command, std::string& output)
{
	output.clear();
	FILE* p = ::popen((command + " 2>&1").c_str(), "r");
	if (!p) return -1;
	std::array<char, 4096> buf{};
	size_t n;
	while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) output.append(buf.data(), n);
	const int status = ::pclose(p);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace placerec::test
