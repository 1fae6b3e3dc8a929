/* Multi-sensor place recognition (placerec). */
#include "TrainApp.h"

#include <mrpt/core/format.h>
#include <placerec/app/CommandLine.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/obs/CObservationAppearance.h>

#include <placerec/pipeline/ModelFiles.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <ostream>

namespace placerec
{
namespace
{
const char* kUsage =
	"usage: placerec-train vocabulary --rawlog TRAIN.rawlog [--rawlog MORE.rawlog ...]\n"
	"                      --stream video|lidar --out STREAM.voc [--config FILE.ini] [--quiet]\n"
	"       placerec-train fabmap --rawlog TRAIN.rawlog [--rawlog MORE.rawlog ...]\n"
	"                      --stream video|lidar --out MODEL.fabmap [--vocabulary STREAM.voc]\n"
	"                      [--config FILE.ini] [--quiet]\n"
	"       placerec-train model --rawlog TRAIN.rawlog [--rawlog MORE.rawlog ...] --out DIR\n"
	"                      [--streams video,lidar] [--config FILE.ini] [--quiet]\n"
	"  vocabulary: k-means of the stream's descriptors: VD-LSD of the scans ([vdlsd]) or SIFT\n"
	"              of the left images ([sift]); [vocabulary_training].\n"
	"  fabmap: Chow-Liu tree and new-place samples ([fabmap_training]) from appearance\n"
	"          vectors: the frames quantised with --vocabulary, else the rawlogs'\n"
	"          CObservationAppearance records.\n"
	"  model: both stages for each stream, into DIR/STREAM.voc and DIR/STREAM.fabmap, and\n"
	"         the manifest DIR/model.ini that placerec-detect --model takes.\n"
	"  --config  INI configuration (default: the shipped placerec.ini)\n";
}  // namespace

bool TrainApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	if (args.empty() || args[0] == "--help")
	{
		out << kUsage;
		return false;
	}
	m_stage = args[0];
	if (m_stage != "fabmap" && m_stage != "vocabulary" && m_stage != "model")
		throw UsageError("unknown training stage '" + m_stage + "' (vocabulary, fabmap, model)");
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
	const CommandLine cl(others, {"stream", "streams", "out", "config", "vocabulary"}, {"quiet"});
	if (m_rawlogs.empty()) throw UsageError("missing required option --rawlog");
	if (m_stage == "model")
	{
		if (cl.has("stream")) throw UsageError("the model stage takes --streams");
		m_streams = splitList(cl.get("streams", "video,lidar"));
		if (m_streams.empty()) throw UsageError("--streams lists no stream");
		for (const auto& s : m_streams)
			if (s != "video" && s != "lidar") throw UsageError("--streams: '" + s + "' is not video or lidar");
	}
	else
	{
		if (cl.has("streams")) throw UsageError("--streams is for the model stage; give --stream");
		m_stream = cl.required("stream");
		if (m_stream != "video" && m_stream != "lidar") throw UsageError("--stream must be video or lidar");
	}
	m_out = cl.required("out");
	m_quiet = cl.has("quiet");
	m_vocabulary = cl.get("vocabulary");
	if (m_stage != "fabmap" && !m_vocabulary.empty()) throw UsageError("--vocabulary is for the fabmap stage");
	m_config = cl.get("config", defaultConfigPath());
	const auto cfg = openAppConfig(m_config);
	m_options.load(*cfg);
	m_vocabulary_options.load(*cfg);
	m_vdlsd.load(*cfg);
	m_sift.load(*cfg);
	m_quantisation.load(*cfg);
	m_reading.load(*cfg);
	return true;
}

int TrainApp::run(std::ostream& out)
{
	if (m_stage == "model") return runModel(out);
	return m_stage == "vocabulary" ? runVocabulary(out) : runFabMap(out);
}

int TrainApp::runModel(std::ostream& out)
{
	namespace fs = std::filesystem;
	const std::string dir = m_out;
	fs::create_directories(dir);
	ModelManifest manifest;
	for (const auto& stream : m_streams)
	{
		m_stream = stream;
		// The vocabulary stage's descriptors are quantised for FAB-MAP, so the
		// frames are read and their features extracted once.
		std::vector<DescriptorMatrix> per_frame;
		m_out = dir + "/" + stream + ".voc";
		const Vocabulary vocabulary = trainVocabulary(out, per_frame);
		const StreamWords words(makeStreamFeatures(stream, m_vdlsd, m_sift), vocabulary, m_quantisation);
		std::vector<WordIds> training;
		for (size_t i = 0; i < per_frame.size(); i += size_t(m_options.subsample_every))
			training.push_back(words.words(per_frame[i]));
		m_out = dir + "/" + stream + ".fabmap";
		writeModel(out, training, per_frame.size(), vocabulary.size(), vocabulary.id());
		manifest.streams[stream] = {stream + ".voc", stream + ".fabmap"};
	}
	m_out = dir;
	writeModelManifest(dir + "/model.ini", manifest);
	out << "  wrote " << dir << "/model.ini\n";
	return 0;
}

namespace
{
/** A cut training drive still trains: on the records before the break. */
void warnTrainingOnThePartBefore(const std::string& path, const RawlogBreak& b)
{
	std::cerr << "placerec-train: warning: " << path << ": " << b.describe() << "; training on the part before it\n";
}
}  // namespace

void TrainApp::forEachTrainingFrame(size_t every, const std::function<void(const SensorFrame&)>& f) const
{
	// `every` counts the frames that carry the stream's sensor.
	const bool lidar = m_stream == "lidar";
	size_t seen = 0;
	for (const auto& path : m_rawlogs)
	{
		ProgressBar progress("placerec-train: frames of " + path);
		DriveReader reader(path, m_reading);
		reader.onBrokenRawlog([&](const RawlogBreak& b) { warnTrainingOnThePartBefore(path, b); });
		reader.read(
			[&](SensorFrame& frame) {
				if ((lidar ? bool(frame.lidar) : bool(frame.stereo)) && seen++ % every == 0) f(frame);
			},
			[&](double fraction) {
				if (!m_quiet) progress.update(fraction);
			});
		if (!m_quiet) progress.finish();
	}
}

int TrainApp::runVocabulary(std::ostream& out)
{
	std::vector<DescriptorMatrix> per_frame;
	trainVocabulary(out, per_frame);
	return 0;
}

Vocabulary TrainApp::trainVocabulary(std::ostream& out, std::vector<DescriptorMatrix>& per_frame) const
{
	const auto features = makeStreamFeatures(m_stream, m_vdlsd, m_sift);
	size_t rows = 0, frames = 0;
	forEachTrainingFrame(size_t(m_vocabulary_options.subsample_every), [&](const SensorFrame& frame) {
		per_frame.push_back(*features->descriptors(frame));
		rows += size_t(per_frame.back().rows());
		frames++;
	});
	if (rows == 0)
		throw InputError(m_rawlogs.front(), "no " + m_stream + " frames with features to train a vocabulary on");
	// Evenly spaced descriptors, at most max_descriptors of them.
	const size_t keep = std::min(rows, size_t(m_vocabulary_options.max_descriptors));
	DescriptorMatrix data(Eigen::Index(keep), Eigen::Index(features->descriptorLength()));
	size_t r = 0, k = 0;
	for (const auto& m : per_frame)
		for (Eigen::Index i = 0; i < m.rows(); i++, r++)
			if (k < keep && r * keep / rows == k) data.row(Eigen::Index(k++)) = m.row(i);
	data.conservativeResize(Eigen::Index(k), data.cols());
	const uint32_t words = uint32_t(std::min<size_t>(size_t(m_vocabulary_options.words), k));
	const auto t0 = std::chrono::steady_clock::now();
	const Vocabulary vocab(
		kMeans(data, words, m_vocabulary_options.max_iterations, m_vocabulary_options.tolerance,
			   uint64_t(m_vocabulary_options.seed)),
		features->descriptorKind());
	const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
	saveVocabulary(m_out, vocab);
	out << mrpt::format(
		"placerec-train: %s vocabulary of %u words from %zu descriptors of %zu frames; k-means in %.2f s\n",
		m_stream.c_str(), vocab.size(), k, frames, seconds)
		<< "  wrote " << m_out << " (" << vocab.id() << ")\n";
	return vocab;
}

int TrainApp::runFabMap(std::ostream& out)
{
	if (!m_vocabulary.empty())
	{
		const auto words = loadStreamWords(m_stream, m_vocabulary, m_vdlsd, m_sift, m_quantisation);
		std::vector<WordIds> training;
		forEachTrainingFrame(size_t(m_options.subsample_every), [&](const SensorFrame& frame) {
			training.push_back(*words->appearance(frame));
		});
		if (training.empty()) throw InputError(m_rawlogs.front(), "no " + m_stream + " frames to train on");
		return writeModel(out, training, training.size(), words->vocabulary().size(), words->vocabulary().id());
	}

	std::vector<WordIds> training;
	std::string vocabulary_id;
	uint32_t vocabulary_size = 0;
	size_t seen = 0;
	for (const auto& path : m_rawlogs)
	{
		RawlogReader reader(path, OnRawlogBreak::EndThere);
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
		if (reader.brokenAt()) warnTrainingOnThePartBefore(path, *reader.brokenAt());
	}
	if (training.empty())
		throw InputError(m_rawlogs.front(), "no '" + m_stream + "' appearance records (CObservationAppearance) to train on");
	return writeModel(out, training, seen, vocabulary_size, vocabulary_id);
}

int TrainApp::writeModel(
	std::ostream& out, const std::vector<WordIds>& training, size_t seen, uint32_t vocabulary_size,
	const std::string& vocabulary_id) const
{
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
