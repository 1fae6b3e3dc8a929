/* Multi-sensor place recognition (placerec). */
#include <placerec/io/AtomicFile.h>
#include <placerec/io/ChecksummedFile.h>
#include <placerec/io/InputError.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace placerec
{
uint64_t fnv1a64(const void* data, size_t n, uint64_t h)
{
	const auto* p = static_cast<const unsigned char*>(data);
	for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 1099511628211ull;
	return h;
}

namespace
{
constexpr size_t kHeader = 8 + 4 + 8 + 8;
}

void writeChecksummedFile(
	const std::string& path, const char (&magic)[8], uint32_t version, const std::string& payload)
{
	AtomicOutputFile out(path);
	{
		std::ofstream f(out.temporaryPath(), std::ios::binary);
		const uint64_t size = payload.size(), sum = fnv1a64(payload.data(), payload.size());
		f.write(magic, 8);
		f.write(reinterpret_cast<const char*>(&version), 4);
		f.write(reinterpret_cast<const char*>(&size), 8);
		f.write(reinterpret_cast<const char*>(&sum), 8);
		f.write(payload.data(), std::streamsize(payload.size()));
		f.flush();
		if (!f) throwWriteFailed(path);
	}
	out.commit();
}

std::string readChecksummedFile(
	const std::string& path, const char (&magic)[8], uint32_t version, const std::string& what)
{
	std::ifstream f(path, std::ios::binary);
	if (!f) throw InputError(path, "cannot open the " + what + " file");
	std::stringstream ss;
	ss << f.rdbuf();
	const std::string all = ss.str();
	if (all.size() < kHeader || std::memcmp(all.data(), magic, 8) != 0)
		throw InputError(path, "not a placerec " + what + " file");
	uint32_t file_version;
	uint64_t size, sum;
	std::memcpy(&file_version, all.data() + 8, 4);
	std::memcpy(&size, all.data() + 12, 8);
	std::memcpy(&sum, all.data() + 20, 8);
	if (file_version != version)
		throw InputError(
			path, what + " format version " + std::to_string(file_version) + ", this build reads version " +
					  std::to_string(version));
	if (all.size() - kHeader != size) throw InputError(path, what + " file is truncated");
	std::string payload = all.substr(kHeader);
	if (fnv1a64(payload.data(), payload.size()) != sum)
		throw InputError(path, what + " file is corrupt (checksum mismatch)");
	return payload;
}

}  // namespace placerec
