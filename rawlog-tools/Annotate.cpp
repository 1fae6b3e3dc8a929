/* Multi-sensor place recognition (placerec). */
// placerec-rawlog annotate: a copy of a rawlog with each frame's bag of
// words (one CObservationAppearance per frame and stream) beside the
// observations the frame was made of.
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/app/ShareDirectory.h>
#include <placerec/config/AppConfig.h>
#include <placerec/io/DriveReader.h>
#include <placerec/io/InputError.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/RawlogWriter.h>
#include <placerec/obs/CObservationAppearance.h>
#include <placerec/pipeline/ModelFiles.h>

#include <filesystem>
#include <map>
#include <ostream>

#include "RawlogTool.h"

namespace placerec::rawlog_tool
{
namespace
{
namespace fs = std::filesystem;

/** Which observation a frame's stream came from: its sensor label and
 * the instant it stands for, as the adaptors convert them (a rotating
 * scan's sweep middle, lidarObservationTime; the instant its words carry). */
using SourceKey = std::pair<std::string, double>;

SourceKey sourceOf(const mrpt::obs::CObservation& o)
{
	double t = mrpt::Clock::toDouble(o.timestamp);
	if (isLidarObservation(o))
	{
		try
		{
			t = lidarObservationTime(o);
		}
		catch (const std::exception&)
		{
			// The reader refused it: no frame has words of it.
		}
	}
	return {o.sensorLabel, t};
}

/** The appearance records of every frame, by the observation each stream
 * of the frame came from. */
struct FrameWords
{
	std::map<SourceKey, std::vector<CObservationAppearance::Ptr>> by_source;
	std::map<std::string, size_t> per_stream;
	DriveSummary summary;
};

FrameWords wordsOfEveryFrame(const std::string& in, const LoopDetectorSettings& settings,
                             const std::vector<StreamModel>& models, std::ostream& out)
{
	FrameWords words;
	DriveReader reader(in, settings.reading);
	reader.onBrokenRawlog(
	    [&](const RawlogBreak& b)
	    { out << "warning: " << in << ": " << b.describe() << "; annotating the drive before it\n"; });
	// A sensor observation that cannot be decoded gets no words; the copy
	// keeps it as it is.
	reader.onBadObservation([&](const InputError& e) { out << "warning: " << e.what() << "\n"; });
	ProgressBar progress("annotate: words");
	words.summary = reader.read(
	    [&](SensorFrame& frame)
	    {
		    for (const StreamModel& m : models)
		    {
			    const std::optional<WordIds> ids = m.words->appearance(frame);
			    if (!ids) continue;
			    auto record = std::make_shared<CObservationAppearance>();
			    record->stream = m.stream();
			    record->vocabulary_id = m.words->vocabulary().id();
			    record->vocabulary_size = m.words->vocabulary().size();
			    record->word_ids = *ids;
			    SourceKey source;
			    if (m.stream() == "lidar")
			    {
				    record->sensorPose = mrpt::poses::CPose3D(frame.lidar->sensor_pose_on_vehicle);
				    source = {frame.lidar->sensor_label, frame.lidar->timestamp_s};
			    }
			    else
			    {
				    record->sensorPose = mrpt::poses::CPose3D(frame.stereo->left_camera_pose_on_vehicle);
				    source = {frame.stereo->sensor_label, frame.stereo->timestamp_s};
			    }
			    record->sensorLabel = source.first + "_BOW";
			    record->timestamp = mrpt::Clock::fromDouble(source.second);
			    record->normalise();
			    words.by_source[source].push_back(record);
			    words.per_stream[m.stream()]++;
		    }
	    },
	    [&](double fraction) { progress.update(fraction); });
	progress.finish();
	return words;
}

/** Writes the rawlog's entries as they were (an observation alone, or the
 * observations of one CSensoryFrame and the actions of one
 * CActionCollection together), each frame's appearance records after the
 * observation its stream came from: in the same sensory frame, or as the
 * next entries. Returns the records of `in` copied. */
size_t copyWithWords(const std::string& in, RawlogWriter& writer, FrameWords& words)
{
	RawlogReader reader(in, OnRawlogBreak::EndThere);
	ProgressBar progress("annotate: copy");
	mrpt::obs::CSensoryFrame frame;
	mrpt::obs::CActionCollection actions;
	size_t group = 0, copied = 0;
	const auto flush = [&]()
	{
		if (frame.size()) writer.write(frame);
		if (actions.size()) writer.write(actions);
		frame.clear();
		actions.clear();
	};
	RawlogItem item;
	while (reader.next(item))
	{
		copied++;
		progress.update(reader.progress());
		if (!item.grouped || item.entry_index != group) flush();
		group = item.entry_index;
		if (item.action)
		{
			actions.insert(*item.action);
			continue;
		}
		std::vector<CObservationAppearance::Ptr> after;
		if (auto it = words.by_source.find(sourceOf(*item.observation)); it != words.by_source.end())
		{
			after = std::move(it->second);
			words.by_source.erase(it);
		}
		if (item.grouped)
		{
			frame.insert(item.observation);
			for (const auto& a : after) frame.insert(a);
			continue;
		}
		writer.write(*item.observation);
		for (const auto& a : after) writer.write(*a);
	}
	flush();
	progress.finish();
	return copied;
}

/** MRPT's external images of `in` where the copy's reader looks for them
 * (`OUT_Images`): hard links where the file system allows, else copies. */
size_t shareImages(const std::string& in, const std::string& out_path)
{
	const fs::path from = imagesDirectoryFor(in), to = imagesDirectoryFor(out_path);
	if (!fs::is_directory(from) || fs::weakly_canonical(from) == fs::weakly_canonical(to)) return 0;
	fs::create_directories(to);
	size_t n = 0;
	for (const auto& entry : fs::recursive_directory_iterator(from))
	{
		const fs::path target = to / fs::relative(entry.path(), from);
		if (entry.is_directory())
		{
			fs::create_directories(target);
			continue;
		}
		std::error_code ec;
		fs::remove(target, ec);
		fs::create_hard_link(entry.path(), target, ec);
		if (ec) fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
		n++;
	}
	return n;
}
}  // namespace

int annotate(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args, {"model", "config"}, {});
	if (cl.positional().size() != 2) throw UsageError("annotate takes IN.rawlog OUT.rawlog");
	const std::string in = cl.positional()[0], out_path = cl.positional()[1];
	if (fs::exists(out_path) && fs::equivalent(in, out_path))
		throw UsageError("annotate writes a copy: OUT.rawlog must not be IN.rawlog");

	LoopDetectorSettings settings;
	settings.load(*openAppConfig(cl.get("config", defaultConfigPath())));
	const std::string model = cl.get("model", defaultModelPath());
	const std::vector<StreamModel> models =
	    loadModel(model, settings.vdlsd, settings.sift, settings.quantisation);

	FrameWords words = wordsOfEveryFrame(in, settings, models, out);
	size_t records = 0, unplaced = 0;
	for (const auto& [stream, n] : words.per_stream) records += n;
	RawlogWriter writer(out_path);
	const size_t copied = copyWithWords(in, writer, words);
	for (const auto& [source, left] : words.by_source) unplaced += left.size();
	if (unplaced)  // the writer, not closed, leaves nothing behind
		throw InputError(
		    in, std::to_string(unplaced) +
		            " frames' sensor observations were not found again on copying (the rawlog changed?)");
	writer.close();
	const size_t images = shareImages(in, out_path);

	out << "wrote " << out_path << ": the " << copied << " observations and actions of " << in << " and "
	    << records << " appearance records (";
	bool first = true;
	for (const auto& [stream, n] : words.per_stream)
		out << (first ? "" : ", ") << stream << " " << n, first = false;
	out << ") for " << words.summary.frames << " frames";
	if (images) out << "; " << images << " external images in " << imagesDirectoryFor(out_path);
	out << "\n";
	return 0;
}

}  // namespace placerec::rawlog_tool
