/* Multi-sensor place recognition (placerec). */
#pragma once
// The project's readers take paths, as users give them: each fuzz input is
// written to a file of this process and read back through the real reader.
// A reader may refuse an input with an exception derived from
// std::exception (InputError, OptionsError, std::runtime_error: the clear
// message a user sees); anything else, a crash, a sanitizer report, a hang
// or an unbounded allocation, is a bug libFuzzer reports.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace placerec::fuzz
{
/** A file of this process, in memory where the system has /dev/shm. */
inline std::string scratchPath(const std::string& name)
{
	const std::string dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
	return dir + "/placerec-fuzz-" + std::to_string(getpid()) + "-" + name;
}

/** Writes `data` to `path` (replacing it). */
inline void writeInput(const std::string& path, const uint8_t* data, size_t size)
{
	std::ofstream out(path, std::ios::binary | std::ios::trunc);
	out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

/** Runs `read` on the input as a file named `name`: refusals are fine. */
template <class Read>
void readRefusingCleanly(const uint8_t* data, size_t size, const std::string& name, Read read)
{
	const std::string path = scratchPath(name);
	writeInput(path, data, size);
	try
	{
		read(path);
	}
	catch (const std::exception&)
	{
	}
	std::remove(path.c_str());
}

}  // namespace placerec::fuzz
