/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/bow/Vocabulary.h>
#include <placerec/core/LidarCloud.h>
#include <placerec/features/VdLsdExtractor.h>

namespace placerec
{
/** The lidar stream's bag of words: VD-LSD descriptors of a scan quantised
 * against the lidar vocabulary, into the scan's appearance vector. */
class LidarWords
{
   public:
	/** Throws std::invalid_argument when the vocabulary was trained for
	 * another descriptor length than the extractor's. */
	LidarWords(const VdLsdOptions& options, Vocabulary vocabulary);

	WordIds appearance(const LidarCloud& cloud) const;
	const Vocabulary& vocabulary() const { return m_vocabulary; }
	const VdLsdExtractor& extractor() const { return m_extractor; }

   private:
	VdLsdExtractor m_extractor;
	Vocabulary m_vocabulary;
};

}  // namespace placerec
