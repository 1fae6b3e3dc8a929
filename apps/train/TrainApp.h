/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/Vocabulary.h>
#include <placerec/bow/VocabularyTrainingOptions.h>
#include <placerec/fabmap/AppearanceVector.h>
#include <placerec/fabmap/FabMapTrainingOptions.h>
#include <placerec/bow/QuantisationOptions.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** placerec-train, the offline stages, in order:
 * - `vocabulary`: the stream's descriptors of the training rawlogs (VD-LSD
 *   of the lidar scans, SIFT of the left images), clustered by k-means into
 *   the stream's vocabulary file.
 * - `fabmap`: the stream's FAB-MAP model (Chow-Liu tree and new-place
 *   samples) from appearance vectors: computed from the frames with
 *   `--vocabulary`, or taken from the rawlogs' CObservationAppearance
 *   records without it.
 * - `model`: both, for each stream, and the manifest placerec-detect loads.
 * Bad input (no training data, a record of another vocabulary or with a
 * word outside it) is an InputError naming the rawlog. */
class TrainApp
{
   public:
	/** Returns false (after printing usage) for --help. */
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

   private:
	int runVocabulary(std::ostream& out);
	/** The stream's vocabulary from the training frames, saved to m_out;
	 * `per_frame` receives the descriptors of each frame used. */
	Vocabulary trainVocabulary(std::ostream& out, std::vector<DescriptorMatrix>& per_frame) const;
	int runModel(std::ostream& out);
	int runFabMap(std::ostream& out);
	int writeModel(
		std::ostream& out, const std::vector<WordIds>& training, size_t seen, uint32_t vocabulary_size,
		const std::string& vocabulary_id) const;
	/** Every `every`-th frame of the training rawlogs with the stream's sensor. */
	void forEachTrainingFrame(size_t every, const std::function<void(const SensorFrame&)>& f) const;

	std::string m_stage;
	std::vector<std::string> m_rawlogs;
	std::string m_stream, m_out, m_config, m_vocabulary;
	std::vector<std::string> m_streams;	 ///< the model stage's
	bool m_quiet = false;
	DriveReaderOptions m_reading;
	VdLsdOptions m_vdlsd;
	SiftOptions m_sift;
	QuantisationOptions m_quantisation;
	VocabularyTrainingOptions m_vocabulary_options;
	FabMapTrainingOptions m_options;
};

}  // namespace placerec
