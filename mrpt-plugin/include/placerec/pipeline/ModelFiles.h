/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/QuantisationOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>
#include <placerec/pipeline/LoopDetector.h>

#include <map>
#include <string>
#include <vector>

namespace placerec
{
/** A trained model: per stream, its vocabulary file and its FAB-MAP model
 * file, listed by an INI manifest (what `placerec-detect --model` takes):
 *
 *     [model]
 *     format = 1
 *     streams = video,lidar
 *     video_vocabulary = video.voc
 *     video_fabmap = video.fabmap
 *     lidar_vocabulary = lidar.voc
 *     lidar_fabmap = lidar.fabmap
 *
 * Paths are relative to the manifest's folder. The part files carry their
 * own version and checksum; the FAB-MAP model records its vocabulary's id,
 * so parts of different trainings are refused. */
struct ModelManifest
{
	struct Parts
	{
		std::string vocabulary, fabmap;	 ///< absolute, or relative to the manifest
	};
	std::map<std::string, Parts> streams;  ///< "video", "lidar"
};

/** Throws InputError naming the file when it is missing, not a model
 * manifest, of another format, or names an unknown stream or no stream. */
ModelManifest readModelManifest(const std::string& path);
/** Written atomically; the parts' paths are written as given. */
void writeModelManifest(const std::string& path, const ModelManifest& manifest);

/** One stream's parts: its vocabulary (checked against the configured
 * descriptors) and FAB-MAP model (checked to record that vocabulary's id
 * and size: an InputError naming the model file otherwise). */
StreamModel loadStreamModel(
	const std::string& stream, const std::string& vocabulary_path, const std::string& fabmap_path,
	const VdLsdOptions& vdlsd, const SiftOptions& sift, const QuantisationOptions& quantisation);

/** Every options struct the loop detector and its model need, loaded from
 * one configuration. */
struct LoopDetectorSettings
{
	DriveReaderOptions reading;
	FabMapOptions fabmap;
	VerificationOptions verification;
	LoopDetectionOptions loops;
	VdLsdOptions vdlsd;
	SiftOptions sift;
	QuantisationOptions quantisation;

	void load(const mrpt::config::CConfigFileBase& config);
	/** The detector with the manifest's model (loadModel's errors). */
	std::unique_ptr<LoopDetector> makeDetector(const std::string& manifest_path) const;
};

/** Loads every stream of the manifest (those in `only`, when not empty):
 * vocabulary (checked against the configured descriptors: a model trained
 * for other descriptors is an InputError) and FAB-MAP model (checked against
 * its vocabulary). */
std::vector<StreamModel> loadModel(
	const std::string& manifest_path, const VdLsdOptions& vdlsd, const SiftOptions& sift,
	const QuantisationOptions& quantisation, const std::vector<std::string>& only = {});

}  // namespace placerec
