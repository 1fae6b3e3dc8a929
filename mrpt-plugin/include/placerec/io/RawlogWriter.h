/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/serialization/CSerializable.h>
#include <placerec/io/AtomicFile.h>

#include <memory>
#include <string>

namespace placerec
{
/** Writes a rawlog in the observations-only format, gz-compressed (MRPT reads
 * plain and compressed rawlogs alike). The file is written under a temporary
 * name and only appears at `path` when close() succeeds, so an interrupted
 * import never leaves a truncated rawlog behind.
 *
 * Images saved externally go to imagesDirectory(), MRPT's `<name>_Images`
 * folder beside the rawlog, where RawLogViewer and RawlogReader find them. */
class RawlogWriter
{
   public:
	explicit RawlogWriter(const std::string& path, int compression_level = 1);
	~RawlogWriter();

	void write(const mrpt::serialization::CSerializable& object);
	/** Flushes and renames the file into place. */
	void close();

	/** Creates (if needed) and returns the external images folder. */
	std::string imagesDirectory() const;
	size_t written() const { return m_written; }

   private:
	struct Impl;
	std::unique_ptr<Impl> m_impl;
	std::string m_path;
	size_t m_written = 0;
};

/** A rawlog path without its extension (`dir/name` of `dir/name.rawlog`),
 * the stem MRPT and the project name companion files after. */
std::string rawlogStem(const std::string& rawlog_path);

/** MRPT's external images folder of a rawlog path (`dir/name_Images`). */
std::string imagesDirectoryFor(const std::string& rawlog_path);

}  // namespace placerec
