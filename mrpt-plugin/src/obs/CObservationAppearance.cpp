/* Multi-sensor place recognition (placerec). */
#include <mrpt/core/initializer.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/serialization/stl_serialization.h>
#include <placerec/obs/CObservationAppearance.h>

#include <algorithm>
#include <ostream>

namespace placerec
{
IMPLEMENTS_SERIALIZABLE(CObservationAppearance, mrpt::obs::CObservation, placerec)

uint8_t CObservationAppearance::serializeGetVersion() const { return 0; }

void CObservationAppearance::serializeTo(mrpt::serialization::CArchive& out) const
{
	out << timestamp << sensorLabel << stream << vocabulary_id << vocabulary_size
		<< word_ids << sensorPose;
}

void CObservationAppearance::serializeFrom(
	mrpt::serialization::CArchive& in, uint8_t version)
{
	switch (version)
	{
		case 0:
			in >> timestamp >> sensorLabel >> stream >> vocabulary_id >>
				vocabulary_size >> word_ids >> sensorPose;
			break;
		default: MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
	}
}

void CObservationAppearance::normalise()
{
	std::sort(word_ids.begin(), word_ids.end());
	word_ids.erase(std::unique(word_ids.begin(), word_ids.end()), word_ids.end());
}

bool CObservationAppearance::isValid() const
{
	for (size_t i = 0; i < word_ids.size(); i++)
	{
		if (word_ids[i] >= vocabulary_size) return false;
		if (i > 0 && word_ids[i] <= word_ids[i - 1]) return false;
	}
	return true;
}

void CObservationAppearance::getDescriptionAsText(std::ostream& o) const
{
	CObservation::getDescriptionAsText(o);
	o << "Appearance stream: " << stream << "\n"
	  << "Vocabulary: " << vocabulary_id << " (" << vocabulary_size << " words)\n"
	  << "Words present: " << word_ids.size() << "\n"
	  << "Sensor pose on vehicle: " << sensorPose << "\n";
}

void registerPlaceRecClasses()
{
	mrpt::rtti::registerClass(CLASS_ID(CObservationAppearance));
}

// Registration at load time, so any program linking the library (or
// loading the plugin) can deserialize the project's classes.
MRPT_INITIALIZER(placerec_register_classes) { registerPlaceRecClasses(); }

}  // namespace placerec
