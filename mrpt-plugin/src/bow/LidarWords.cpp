/* Multi-sensor place recognition (placerec). */
#include <placerec/bow/LidarWords.h>

#include <stdexcept>

namespace placerec
{
LidarWords::LidarWords(const VdLsdOptions& options, Vocabulary vocabulary)
	: m_extractor(options), m_vocabulary(std::move(vocabulary))
{
	if (size_t(m_vocabulary.descriptorLength()) != m_extractor.descriptorLength())
		throw std::invalid_argument(
			"lidar vocabulary of descriptor length " + std::to_string(m_vocabulary.descriptorLength()) +
			" but [vdlsd] gives descriptors of length " + std::to_string(m_extractor.descriptorLength()));
}

WordIds LidarWords::appearance(const LidarCloud& cloud) const
{
	const VdLsdFeatures f = m_extractor.extract(cloud.points_sensor);
	return m_vocabulary.appearance(f.descriptors);
}

}  // namespace placerec
