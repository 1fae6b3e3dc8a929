/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/obs/CAction.h>
#include <mrpt/obs/CObservation.h>
#include <placerec/io/RawlogBreak.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace placerec
{
/** One rawlog entry as the pipeline consumes it: an observation, or an
 * action (robot movement) of the actions/sensory-frames format. */
struct RawlogItem
{
	mrpt::obs::CObservation::Ptr observation;
	mrpt::obs::CAction::Ptr action;
	/** Index of the top-level object in the file this item came from. */
	size_t entry_index = 0;
	/** It came inside a CSensoryFrame or a CActionCollection (the
	 * actions/sensory-frames format) rather than on its own; the items of
	 * one such entry share its entry_index. */
	bool grouped = false;
};

/** Streams a rawlog, plain or gz-compressed, in either MRPT format
 * (observations only, or CActionCollection / CSensoryFrame pairs), without
 * loading it whole. Sensory frames and action collections are unrolled into
 * one item per observation or action.
 *
 * Images stored externally are resolved against the rawlog's images folder
 * (MRPT's `<name>_Images` beside it), which the constructor makes the
 * process-wide CImage base path.
 *
 * Errors are InputError naming the file: missing, not a rawlog, or, with
 * OnRawlogBreak::Throw, truncated/corrupt (with the entry index and byte
 * offset where it broke). With OnRawlogBreak::EndThere a rawlog that breaks
 * part way ends before the broken record, and brokenAt() says where and
 * how. The file is only ever opened for reading. */
class RawlogReader
{
   public:
	explicit RawlogReader(const std::string& path, OnRawlogBreak on_break = OnRawlogBreak::Throw);
	~RawlogReader();

	/** Fills `item` with the next observation or action; false at the end
	 * (of the file, or before a break with OnRawlogBreak::EndThere). */
	bool next(RawlogItem& item);

	/** Set once the reader has stopped at a break (EndThere only). */
	const std::optional<RawlogBreak>& brokenAt() const;

	/** Fraction of the (compressed) file consumed so far, in [0, 1]. */
	double progress() const;
	const std::string& path() const { return m_path; }
	const std::string& imagesDirectory() const { return m_images_dir; }

   private:
	struct Impl;
	std::unique_ptr<Impl> m_impl;
	std::string m_path, m_images_dir;
};

}  // namespace placerec
