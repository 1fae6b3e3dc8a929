/* Multi-sensor place recognition (placerec). */
#include <mrpt/config/CConfigFile.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/pipeline/ModelFiles.h>

#include <algorithm>
#include <filesystem>
#include <ostream>

#include "../bow/NearestCentre.h"

namespace placerec
{
namespace
{
constexpr int kManifestFormat = 1;
}

ModelManifest readModelManifest(const std::string& path)
{
	if (!mrpt::system::fileExists(path)) throw InputError(path, "model manifest does not exist");
	const mrpt::config::CConfigFile ini(path);
	if (!ini.sectionExists("model"))
		throw InputError(path, "not a placerec model manifest (no [model] section; placerec-train model writes one)");
	const int format = ini.read_int("model", "format", 0);
	if (format != kManifestFormat)
		throw InputError(
			path, "model manifest format " + std::to_string(format) + ", this build reads format " +
					  std::to_string(kManifestFormat));
	ModelManifest m;
	const auto dir = std::filesystem::path(path).parent_path();
	for (const auto& s : splitList(ini.read_string("model", "streams", "")))
	{
		if (s != "video" && s != "lidar") throw InputError(path, "unknown stream '" + s + "' (video, lidar)");
		ModelManifest::Parts p;
		for (auto [key, out] : {std::pair{s + "_vocabulary", &p.vocabulary}, std::pair{s + "_fabmap", &p.fabmap}})
		{
			const std::string v = ini.read_string("model", key, "");
			if (v.empty()) throw InputError(path, "stream '" + s + "' has no " + key);
			*out = std::filesystem::path(v).is_absolute() ? v : (dir / v).string();
		}
		m.streams[s] = p;
	}
	if (m.streams.empty()) throw InputError(path, "model manifest lists no stream");
	return m;
}

void writeModelManifest(const std::string& path, const ModelManifest& manifest)
{
	writeTextFileAtomically(path, [&](std::ostream& o) {
		o << "# placerec model: a vocabulary and a FAB-MAP model per stream (placerec-train model).\n"
		  << "[model]\nformat = " << kManifestFormat << "\nstreams = ";
		std::string sep;
		for (const auto& [s, p] : manifest.streams) o << std::exchange(sep, ",") << s;
		o << "\n";
		for (const auto& [s, p] : manifest.streams)
			o << s << "_vocabulary = " << p.vocabulary << "\n" << s << "_fabmap = " << p.fabmap << "\n";
		// k-means and the training words were assigned by this kernel;
		// another rounds near-ties differently, so the same drives train
		// the same bytes only where it runs (read by no loader: a record
		// of how the model was made).
		o << "nearest_centre_kernel = " << detail::kernelName(detail::fastestKernel()) << "\n";
	});
}

StreamModel loadStreamModel(
	const std::string& stream, const std::string& vocabulary_path, const std::string& fabmap_path,
	const VdLsdOptions& vdlsd, const SiftOptions& sift, const QuantisationOptions& quantisation)
{
	StreamModel sm;
	sm.words = loadStreamWords(stream, vocabulary_path, vdlsd, sift, quantisation);
	sm.fabmap = std::make_shared<FabMapModel>(loadFabMapModel(fabmap_path));
	const auto& voc = sm.words->vocabulary();
	// Strict: a model trained on computed words always records its
	// vocabulary's id.
	if (sm.fabmap->vocabularySize() != voc.size() || sm.fabmap->vocabulary_id != voc.id())
		throw InputError(
			fabmap_path, "FAB-MAP model is for vocabulary '" + sm.fabmap->vocabulary_id + "' (" +
							 std::to_string(sm.fabmap->vocabularySize()) + " words), not for " + vocabulary_path +
							 " ('" + voc.id() + "', " + std::to_string(voc.size()) + " words)");
	return sm;
}

std::vector<StreamModel> loadModel(
	const std::string& manifest_path, const VdLsdOptions& vdlsd, const SiftOptions& sift,
	const QuantisationOptions& quantisation, const std::vector<std::string>& only)
{
	const ModelManifest m = readModelManifest(manifest_path);
	std::vector<StreamModel> out;
	// Video first: the order of the streams in every output.
	for (const char* s : {"video", "lidar"})
	{
		const auto it = m.streams.find(s);
		if (it == m.streams.end()) continue;
		if (!only.empty() && std::find(only.begin(), only.end(), s) == only.end()) continue;
		out.push_back(loadStreamModel(s, it->second.vocabulary, it->second.fabmap, vdlsd, sift, quantisation));
	}
	return out;
}

void LoopDetectorSettings::load(const mrpt::config::CConfigFileBase& config)
{
	reading.load(config);
	fabmap.load(config);
	verification.load(config);
	loops.load(config);
	vdlsd.load(config);
	sift.load(config);
	quantisation.load(config);
}

std::unique_ptr<LoopDetector> LoopDetectorSettings::makeDetector(const std::string& manifest_path) const
{
	return std::make_unique<LoopDetector>(
		loadModel(manifest_path, vdlsd, sift, quantisation), fabmap, verification, loops);
}

}  // namespace placerec
