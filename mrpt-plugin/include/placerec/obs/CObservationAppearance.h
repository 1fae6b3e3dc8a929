/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/obs/CObservation.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <string>
#include <vector>

namespace placerec
{
/** The bag-of-words appearance of one frame for one sensor stream: which
 * words of a trained vocabulary are present (the binary appearance vector
 * Z_k of FAB-MAP, stored sparsely as sorted word ids).
 *
 * It is an MRPT observation so that a rawlog can carry precomputed
 * appearances next to the raw sensor data, and stock MRPT tools
 * (rawlog-edit, RawLogViewer) can list and inspect it once the project's
 * plugin is loaded (`--plugins libplacerec_mrpt_plugin.so`). */
class CObservationAppearance : public mrpt::obs::CObservation
{
	DEFINE_SERIALIZABLE(CObservationAppearance, placerec)

   public:
	/** "video" (SIFT words) or "lidar" (VD-LSD words). */
	std::string stream;
	/** Identifies the vocabulary the ids refer to (its file's checksum). */
	std::string vocabulary_id;
	uint32_t vocabulary_size = 0;
	/** Present words, strictly increasing, each < vocabulary_size. */
	std::vector<uint32_t> word_ids;
	/** Pose of the sensor the words came from, on the vehicle. */
	mrpt::poses::CPose3D sensorPose;

	/** Sorts and de-duplicates word_ids. */
	void normalise();
	/** True when word_ids is strictly increasing and within the vocabulary. */
	bool isValid() const;

	void getSensorPose(mrpt::poses::CPose3D& out) const override { out = sensorPose; }
	void setSensorPose(const mrpt::poses::CPose3D& p) override { sensorPose = p; }
	void getDescriptionAsText(std::ostream& o) const override;
};

/** Registers the project's serializable classes with MRPT's class factory.
 * Runs when the library is loaded; calling it again is harmless. */
void registerPlaceRecClasses();

}  // namespace placerec
