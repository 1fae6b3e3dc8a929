/* Multi-sensor place recognition (placerec). */
#pragma once

#include <cstdint>
#include <string>

namespace placerec
{
/** How a rawlog broke off part way. */
enum class RawlogBreakKind
{
	/** The file ends inside a record: a recording cut by a power loss, a
	 * full disk or a copy that stopped. Everything before it is whole. */
	Cut,
	/** A record cannot be decoded and more data follows it. MRPT's format
	 * has no record markers to resynchronise on, so reading stops there. */
	Corrupt,
};

/** What a reader does at a record it cannot read (after the first: a file
 * whose first record is unreadable is not a rawlog, always an error). */
enum class OnRawlogBreak
{
	Throw,	///< InputError naming the file, the entry and the byte
	EndThere,  ///< the rawlog ends before the broken record; the break is reported
};

/** Where a rawlog broke off, and why. */
struct RawlogBreak
{
	RawlogBreakKind kind = RawlogBreakKind::Cut;
	size_t entry = 0;  ///< index of the record that could not be read (= records read whole)
	uint64_t byte = 0;	///< its offset in the uncompressed stream
	std::string reason;	 ///< the decoder's reason, one line

	/** "truncated rawlog: it ends inside entry N (byte B of the uncompressed
	 * stream): reason", or "corrupt rawlog at entry N ...". */
	std::string describe() const;
	const char* kindName() const { return kind == RawlogBreakKind::Cut ? "cut" : "corrupt"; }
};

/** The line of an exception's text that says what went wrong: MRPT's
 * exceptions open with a banner and end with a call stack, neither of which
 * a user needs. */
std::string exceptionReason(const std::string& what);

}  // namespace placerec
