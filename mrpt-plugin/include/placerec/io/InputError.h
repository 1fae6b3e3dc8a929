/* Multi-sensor place recognition (placerec). */
#pragma once

#include <stdexcept>
#include <string>

namespace placerec
{
/** Bad input: a file that is missing, truncated or malformed. The message
 * always starts with the file's path so that the user knows which file to
 * fix: "PATH: what is wrong". Every reader in the project throws this type
 * for problems with its input, and never crashes. */
class InputError : public std::runtime_error
{
   public:
	InputError(const std::string& path, const std::string& what)
		: std::runtime_error(path + ": " + what), m_path(path)
	{
	}
	const std::string& path() const { return m_path; }

   private:
	std::string m_path;
};

}  // namespace placerec
