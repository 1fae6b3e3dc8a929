/* Multi-sensor place recognition (placerec). */
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace placerec
{
/** An output file written under a temporary name beside its final path and
 * renamed onto it by commit(). If the writer fails (exception, crash, kill)
 * the final path keeps whatever it held before: a half-written output never
 * replaces a good one. Destroying an uncommitted AtomicOutputFile removes the
 * temporary file. */
class AtomicOutputFile
{
   public:
	explicit AtomicOutputFile(std::string final_path);
	~AtomicOutputFile();
	AtomicOutputFile(const AtomicOutputFile&) = delete;
	AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

	/** Where the writer must write. */
	const std::string& temporaryPath() const { return m_tmp_path; }
	const std::string& finalPath() const { return m_final_path; }

	/** Renames the temporary file onto the final path. Throws
	 * std::runtime_error naming the file when the rename fails. */
	void commit();

   private:
	std::string m_final_path, m_tmp_path;
	bool m_committed = false;
};

/** Writes a text file atomically: `write` fills the stream, then the file is
 * flushed, checked and renamed onto `path`. Throws std::runtime_error naming
 * the file on any write error. */
void writeTextFileAtomically(
	const std::string& path, const std::function<void(std::ostream&)>& write);

/** Throws std::runtime_error "PATH: write failed (REASON)", the reason
 * being errno's text (a full disk, a file-size limit) when it is set. Call
 * it right after the failed write or flush. */
[[noreturn]] void throwWriteFailed(const std::string& path);

/** Writes a small file in the existing folder `dir` and removes it:
 * creating a folder can succeed where writing a file fails (a quota, a
 * read-only bind mount), and a tool should know before hours of work.
 * Empty when the write worked, else why not (errno's text). */
std::string folderWriteFailure(const std::string& dir);

}  // namespace placerec
