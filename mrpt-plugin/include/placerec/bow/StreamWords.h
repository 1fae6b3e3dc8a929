/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/QuantisationOptions.h>
#include <placerec/bow/Vocabulary.h>
#include <placerec/bow/VocabularyTree.h>
#include <placerec/features/LocatedFeatures.h>
#include <placerec/features/SiftOptions.h>
#include <placerec/features/VdLsdOptions.h>
#include <placerec/io/DriveReader.h>

#include <memory>
#include <optional>
#include <string>

namespace placerec
{
/** A frame's features of one stream: every descriptor (they make its bag of
 * words) and those with a 3-D position in the vehicle frame (they verify
 * its loops). For the lidar stream both are the VD-LSD salient points; for
 * the video stream, the left image's SIFT features and the subset matched
 * in the right image and triangulated. */
struct StreamFrameFeatures
{
	DescriptorMatrix descriptors;
	LocatedFeatures located;
};

/** A sensor stream's features of a frame: VD-LSD of the lidar scan
 * ("lidar"), or SIFT of the left image ("video"). */
class StreamFeatures
{
   public:
	virtual ~StreamFeatures() = default;
	virtual std::string stream() const = 0;
	/** The descriptor kind its vocabularies are trained for ("vdlsd", "sift"). */
	virtual std::string descriptorKind() const = 0;
	virtual int descriptorLength() const = 0;
	/** The frame's descriptors, or nullopt when it lacks the stream's sensor. */
	virtual std::optional<DescriptorMatrix> descriptors(const SensorFrame& frame) const = 0;
	/** Descriptors and located features (for the video stream this also
	 * runs SIFT on the right image), or nullopt without the sensor. */
	virtual std::optional<StreamFrameFeatures> extract(const SensorFrame& frame) const = 0;
};

/** Throws std::invalid_argument for a stream other than "video" or "lidar". */
std::unique_ptr<StreamFeatures> makeStreamFeatures(
	const std::string& stream, const VdLsdOptions& vdlsd, const SiftOptions& sift);

/** A stream's bag of words: its features of a frame quantised against the
 * stream's vocabulary into the frame's appearance vector. */
class StreamWords
{
   public:
	/** Throws std::invalid_argument when the vocabulary was trained for
	 * another descriptor kind or length than the features give. */
	StreamWords(
		std::unique_ptr<StreamFeatures> features, Vocabulary vocabulary,
		const QuantisationOptions& quantisation = QuantisationOptions{});

	std::optional<WordIds> appearance(const SensorFrame& frame) const;
	/** The appearance vector of descriptors of the stream's kind. */
	WordIds words(const DescriptorMatrix& descriptors) const;
	const Vocabulary& vocabulary() const { return m_vocabulary; }
	const StreamFeatures& features() const { return *m_features; }

   private:
	std::unique_ptr<StreamFeatures> m_features;
	Vocabulary m_vocabulary;
	std::unique_ptr<VocabularyTree> m_tree;	 ///< set for the tree quantiser
};

/** The stream's features with its vocabulary file, checked to be of the
 * descriptor kind and length the features give (InputError otherwise). */
std::unique_ptr<StreamWords> loadStreamWords(
	const std::string& stream, const std::string& vocabulary_path, const VdLsdOptions& vdlsd,
	const SiftOptions& sift, const QuantisationOptions& quantisation);

}  // namespace placerec
