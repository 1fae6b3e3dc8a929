/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/io/CStream.h>

#include <cstdint>
#include <optional>
#include <string>

namespace placerec
{
/** A rawlog file read through zlib, gzip-compressed or plain (zlib reads a
 * plain file as it is), as an MRPT stream for CArchive. What MRPT's
 * CFileGZInputStream does, and two things it does not tell: how far into
 * the file on disk the reading is (its getPosition() is the offset in the
 * uncompressed data, which divided by the size on disk runs ahead of the
 * reading, past 100% half way through a compressed rawlog), and whether a
 * read stopped on damaged compressed data rather than at the end. */
class GzFileStream : public mrpt::io::CStream
{
   public:
	GzFileStream() = default;
	~GzFileStream() override;
	GzFileStream(const GzFileStream&) = delete;
	GzFileStream& operator=(const GzFileStream&) = delete;

	/** False when the file cannot be opened for reading. */
	bool open(const std::string& path);

	/** Reads up to `n` uncompressed bytes; fewer at the end of the data, or
	 * where the compressed data is damaged (then error() says how). */
	size_t Read(void* buf, size_t n) override;
	size_t Write(const void*, size_t) override { return 0; }
	uint64_t Seek(int64_t, TSeekOrigin) override { return 0; }
	/** The file's size on disk. */
	uint64_t getTotalBytesCount() const override { return m_file_size; }
	/** The uncompressed bytes read so far. */
	uint64_t getPosition() const override { return m_position; }
	/** How far into the file on disk the reading is (compressed bytes
	 * consumed, zlib's gzoffset). */
	uint64_t compressedPosition() const;
	/** zlib's message once a read met damaged compressed data. */
	const std::optional<std::string>& error() const { return m_error; }

   private:
	void* m_file = nullptr;	 ///< zlib's gzFile
	uint64_t m_file_size = 0, m_position = 0;
	std::optional<std::string> m_error;
};

}  // namespace placerec
