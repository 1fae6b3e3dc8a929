/* Multi-sensor place recognition (placerec). */
// placerec-rawlog info: what a rawlog holds and what the pipeline can use.
#include <mrpt/core/format.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/io/LidarAdaptor.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/obs/CObservationAppearance.h>

#include <map>
#include <ostream>

#include "RawlogTool.h"

namespace placerec::rawlog_tool
{
namespace
{
struct SensorStats
{
	size_t count = 0;
	double first_s = 0, last_s = 0;
	std::string use;
};

/** Model and point count of a lidar stream's first scan, as the pipeline
 * decodes it, or why it cannot. */
std::string lidarDetail(const mrpt::obs::CObservation& obs)
{
	try
	{
		const auto cloud = lidarCloudFromObservation(obs, LidarReadingOptions{});
		return " (" + (cloud->lidar_model.empty() ? std::string("unknown model") : cloud->lidar_model) + ", " +
			std::to_string(cloud->size()) + " points in the first scan)";
	}
	catch (const std::exception& e)
	{
		return std::string(" (cannot decode: ") + e.what() + ")";
	}
}

std::string pipelineUse(const mrpt::obs::CObservation* obs, const mrpt::obs::CAction* act)
{
	if (act) return "odometry (increments)";
	if (isLidarObservation(*obs)) return "lidar stream";
	if (dynamic_cast<const mrpt::obs::CObservationStereoImages*>(obs)) return "video stream";
	if (dynamic_cast<const mrpt::obs::CObservationOdometry*>(obs)) return "odometry";
	if (dynamic_cast<const mrpt::obs::CObservationGPS*>(obs)) return "GPS (ENU track)";
	if (const auto* a = dynamic_cast<const CObservationAppearance*>(obs))
		return a->stream + " words (train fabmap, detect --fabmap-" + a->stream + ")";
	return "not used";
}
}  // namespace

int info(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args, {}, {});
	if (cl.positional().size() != 1) throw UsageError("expected exactly one rawlog");
	// A cut recording is described up to its break, which is reported.
	RawlogReader reader(cl.positional()[0], OnRawlogBreak::EndThere);

	// Keyed by class and sensor label, in first-seen order.
	std::map<std::pair<std::string, std::string>, SensorStats> stats;
	std::vector<std::pair<std::string, std::string>> order;
	size_t entries = 0;
	RawlogItem item;
	while (reader.next(item))
	{
		entries = item.entry_index + 1;
		const mrpt::rtti::CObject* o = item.observation ? static_cast<const mrpt::rtti::CObject*>(item.observation.get())
														: item.action.get();
		const std::string label = item.observation ? item.observation->sensorLabel : "(action)";
		const auto key = std::make_pair(std::string(o->GetRuntimeClass()->className), label);
		const double t = mrpt::Clock::toDouble(item.observation ? item.observation->timestamp : item.action->timestamp);
		auto [it, inserted] = stats.try_emplace(key);
		auto& s = it->second;
		if (inserted)
		{
			order.push_back(key);
			s.first_s = t;
			s.use = pipelineUse(item.observation.get(), item.action.get());
			if (item.observation && isLidarObservation(*item.observation)) s.use += lidarDetail(*item.observation);
		}
		s.count++;
		s.last_s = t;
	}

	out << "rawlog: " << reader.path() << "\n";
	out << "entries: " << entries << "\n";
	if (reader.brokenAt()) out << "broken: " << reader.brokenAt()->describe() << "\n";
	out << "images folder: "
		<< (mrpt::system::directoryExists(reader.imagesDirectory()) ? reader.imagesDirectory() : std::string("(none)"))
		<< "\n\n";
	out << mrpt::format("%-40s %-14s %7s %9s %10s  %s\n", "class", "label", "count", "rate_hz", "span_s", "pipeline use");
	double t0 = 0, t1 = 0;
	bool first = true;
	for (const auto& key : order)
	{
		const auto& s = stats[key];
		const double span = s.last_s - s.first_s;
		const double rate = (s.count > 1 && span > 0) ? (s.count - 1) / span : 0.0;
		out << mrpt::format(
			"%-40s %-14s %7zu %9.3f %10.3f  %s\n", key.first.c_str(), key.second.c_str(), s.count, rate,
			span, s.use.c_str());
		if (first || s.first_s < t0) t0 = s.first_s;
		if (first || s.last_s > t1) t1 = s.last_s;
		first = false;
	}
	out << mrpt::format("\ntime span: %.3f s (%.6f to %.6f)\n", t1 - t0, t0, t1);
	return 0;
}

}  // namespace placerec::rawlog_tool
