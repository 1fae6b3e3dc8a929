/* Multi-sensor place recognition (placerec). */
// A stream's model files, vocabulary and FAB-MAP model: checksummed
// containers, so a mutated file would only ever reach the checksum. The
// input is a selector byte (even: vocabulary, odd: FAB-MAP model) and a
// payload that the real writer wraps in a valid container, with the
// format's magic and version taken from a file the real writer saved; the
// loader then parses the payload. With PLACEREC_FUZZ_SEEDS=DIR set, the
// target first writes seeds to DIR: real payloads of a small vocabulary
// and model (share/scripts/fuzz.sh does, so the seeds follow the formats).
#include <placerec/bow/Vocabulary.h>
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/ChecksummedFile.h>

#include <cstdlib>
#include <cstring>

#include "FuzzFile.h"

namespace
{
/** A format's container header, from a file its writer saved. */
struct Container
{
	char magic[8];
	uint32_t version = 0;
	std::string payload;  ///< of that file
};

Container containerOf(const std::string& path)
{
	std::ifstream in(path, std::ios::binary);
	const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
	Container c;
	std::memcpy(c.magic, all.data(), 8);
	std::memcpy(&c.version, all.data() + 8, 4);
	c.payload = all.substr(8 + 4 + 8 + 8);
	return c;
}

Container vocabulary_format, model_format;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
	using namespace placerec;
	// Four 8-dimensional words, and a model of six training places.
	DescriptorMatrix centres(4, 8);
	for (int i = 0; i < centres.size(); i++) centres.data()[i] = float((i * 37) % 11) / 11.0f;
	const Vocabulary vocabulary(centres, "vdlsd");
	const std::string vocabulary_path = fuzz::scratchPath("seed.voc"), model_path = fuzz::scratchPath("seed.fabmap");
	saveVocabulary(vocabulary_path, vocabulary);
	const std::vector<WordIds> places{{0, 1}, {1, 2}, {2, 3}, {0, 3}, {0, 1, 2}, {3}};
	saveFabMapModel(model_path, learnFabMapModel(places, 4, 1.0, 3, vocabulary.id()));
	vocabulary_format = containerOf(vocabulary_path);
	model_format = containerOf(model_path);
	std::remove(vocabulary_path.c_str());
	std::remove(model_path.c_str());
	if (const char* dir = std::getenv("PLACEREC_FUZZ_SEEDS"))
	{
		std::ofstream(std::string(dir) + "/vocabulary", std::ios::binary) << '\0' << vocabulary_format.payload;
		std::ofstream(std::string(dir) + "/fabmap", std::ios::binary) << '\1' << model_format.payload;
	}
	return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
	using namespace placerec;
	if (size == 0) return 0;
	const bool model = data[0] & 1;
	const Container& format = model ? model_format : vocabulary_format;
	const std::string payload(reinterpret_cast<const char*>(data) + 1, size - 1);
	const std::string path = fuzz::scratchPath(model ? "model.fabmap" : "words.voc");
	writeChecksummedFile(path, format.magic, format.version, payload);
	try
	{
		if (model)
			(void)loadFabMapModel(path);
		else
			(void)loadVocabulary(path, "vdlsd");
	}
	catch (const std::exception&)
	{
	}
	std::remove(path.c_str());
	return 0;
}
