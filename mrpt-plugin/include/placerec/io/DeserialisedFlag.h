/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/io/InputError.h>

#include <cstring>
#include <string>

namespace placerec
{
/** A bool member of an observation as MRPT deserialised it. MRPT reads a
 * bool from its byte in the file, so a corrupt record can leave a bool
 * holding neither 0 nor 1, and testing such a bool is undefined behaviour
 * (found by the RawlogRecords fuzz target). Its byte is read instead: 0
 * and 1 are false and true, any other value is an InputError naming
 * `source` and the flag. */
inline bool deserialisedFlag(const bool& flag, const std::string& source, const std::string& name)
{
	unsigned char byte;
	static_assert(sizeof(bool) == 1, "a bool is one byte");
	std::memcpy(&byte, &flag, 1);
	if (byte > 1)
		throw InputError(source, "corrupt record: its flag '" + name + "' holds " + std::to_string(byte) +
									 ", neither 0 nor 1");
	return byte == 1;
}

}  // namespace placerec
