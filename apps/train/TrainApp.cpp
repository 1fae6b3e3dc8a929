/* Multi-sensor place recognition (placerec). */
#include "TrainApp.h"

#include <mrpt/core/format.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/obs/CObservationAppearance.h>

#include <chrono>
#include <ostream>

namespace placerec
{
namespace
{
const char* kUsage =
	"usage: placerec-train fabmap --rawlog TRAIN.rawlog [--rawlog MORE.rawlog ...]\n"
	"                      --stream video|lidar --out MODEL.fabmap [--config FILE.ini] [--quiet]\n"
	"  --config  INI configuration, section [fabmap_training] (default: the shipped placerec.ini)\n"
	"  Learns the stream's Chow-Liu tree and new-place samples from the\n"
	"  CObservationAppearance records of the training rawlogs.\n";
}  // namespace

bool TrainApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	if (args.empty() || args[0] == "--help")
	{
		out << kUsage;
		return false;
	}
	if (args[0] != "fabmap") throw UsageError("unknown training stage '" + args[0] + "' (fabmap)");
	std::vector<std::string> rest(args.begin() + 1, args.end());
	// --rawlog may repeat: collect every occurrence before parsing the rest.
	std::vector<std::string> others;
	for (size_t i = 0; i < rest.size(); i++)
	{
		if (rest[i] == "--rawlog")
		{
			if (i + 1 >= rest.size()) throw UsageError("option --rawlog needs a value");
			m_rawlogs.push_back(rest[++i]);
		}
		else
			others.push_back(rest[i]);
	}
	const CommandLine cl(others, {"stream", "out", "config"}, {"quiet"});
	if (m_rawlogs.empty()) throw UsageError("missing required option --rawlog");
	m_stream = cl.required("stream");
	if (m_stream != "video" && m_stream != "lidar") throw UsageError("--stream must be video or lidar");
	m_out = cl.required("out");
	m_quiet = cl.has("quiet");
	m_config = cl.get("config", defaultConfigPath());
	m_options.load(*openAppConfig(m_config));
	return true;
}

int TrainApp::run(std::ostream& out)
{
	std::vector<WordIds> training;
	std::string vocabulary_id;
	uint32_t vocabulary_size = 0;
	size_t seen = 0;
	for (const auto& path : m_rawlogs)
	{
		RawlogReader reader(path);
		ProgressBar progress("placerec-train: reading " + path);
		RawlogItem item;
		while (reader.next(item))
		{
			const auto* a = dynamic_cast<const CObservationAppearance*>(item.observation.get());
			if (!a || a->stream != m_stream) continue;
			const std::string where = "entry " + std::to_string(item.entry_index);
			if (vocabulary_size == 0)
			{
				vocabulary_size = a->vocabulary_size;
				vocabulary_id = a->vocabulary_id;
				if (vocabulary_size == 0) throw InputError(path, where + ": appearance record with a vocabulary of 0 words");
			}
			if (a->vocabulary_size != vocabulary_size || a->vocabulary_id != vocabulary_id)
				throw InputError(
					path, where + ": vocabulary '" + a->vocabulary_id + "' (" + std::to_string(a->vocabulary_size) +
							  " words) differs from the training set's '" + vocabulary_id + "' (" +
							  std::to_string(vocabulary_size) + " words)");
			try
			{
				checkAppearanceVector(a->word_ids, vocabulary_size);
			}
			catch (const std::invalid_argument& e)
			{
				throw InputError(path, where + ": " + e.what());
			}
			if (seen++ % size_t(m_options.subsample_every) == 0) training.push_back(a->word_ids);
			if (!m_quiet) progress.update(reader.progress(), std::to_string(training.size()) + " frames");
		}
		if (!m_quiet) progress.finish(std::to_string(training.size()) + " frames");
	}
	if (training.empty())
		throw InputError(m_rawlogs.front(), "no '" + m_stream + "' appearance records (CObservationAppearance) to train on");

	const auto t0 = std::chrono::steady_clock::now();
	const FabMapModel model = learnFabMapModel(
		training, vocabulary_size, m_options.laplace_alpha, size_t(m_options.new_place_samples), vocabulary_id);
	const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
	saveFabMapModel(m_out, model);
	out << mrpt::format(
		"placerec-train: %s stream, %zu training frames (of %zu), %u words; Chow-Liu tree in %.2f s\n",
		m_stream.c_str(), training.size(), seen, vocabulary_size, seconds)
		<< "  wrote " << m_out << " (" << model.new_place_samples.size() << " new-place samples)\n";
	return 0;
}

}  // namespace placerec
