/* Multi-sensor place recognition (placerec). */
#include <mrpt/img/CImage.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/io/RawlogWriter.h>

#include <deque>

#include "GzFileStream.h"

namespace placerec
{
struct RawlogReader::Impl
{
	/** Its position (the uncompressed bytes the archive consumed) tells a
	 * clean end of file (nothing of the next object read) from a
	 * truncated object. */
	GzFileStream file;
	std::deque<RawlogItem> queued;
	size_t entry_index = 0;
	bool at_end = false;
	OnRawlogBreak on_break = OnRawlogBreak::Throw;
	std::optional<RawlogBreak> broken_at;
};

RawlogReader::RawlogReader(const std::string& path, OnRawlogBreak on_break)
	: m_impl(std::make_unique<Impl>()), m_path(path)
{
	m_impl->on_break = on_break;
	if (!mrpt::system::fileExists(path))
		throw InputError(path, "rawlog file does not exist");
	if (mrpt::system::directoryExists(path))
		throw InputError(path, "is a directory, not a rawlog file");
	if (!m_impl->file.open(path))
		throw InputError(path, "cannot open the rawlog file for reading");
	if (m_impl->file.getTotalBytesCount() == 0)
		throw InputError(path, "rawlog file is empty");
	// MRPT's own layout first (`name_Images`), then its other guesses.
	m_images_dir = imagesDirectoryFor(path);
	if (!mrpt::system::directoryExists(m_images_dir))
		m_images_dir = mrpt::obs::CRawlog::detectImagesDirectory(path);
	mrpt::img::CImage::setImagesPathBase(m_images_dir);
}

RawlogReader::~RawlogReader() = default;

bool RawlogReader::next(RawlogItem& item)
{
	auto& d = *m_impl;
	while (d.queued.empty())
	{
		if (d.at_end) return false;
		const uint64_t before = d.file.getPosition();
		mrpt::serialization::CSerializable::Ptr obj;
		try
		{
			auto ar = mrpt::serialization::archiveFrom(d.file);
			obj = ar.ReadObject();
		}
		catch (const std::exception& e)
		{
			// Damaged compressed data ends the reads as the end of the
			// file would: zlib's error tells them apart.
			const std::optional<std::string>& gzip_error = d.file.error();
			if (d.file.getPosition() == before && !gzip_error)
			{
				d.at_end = true;
				if (d.entry_index == 0)
					throw InputError(m_path, "rawlog holds no objects");
				return false;
			}
			const std::string reason =
				gzip_error ? "damaged compressed data (zlib: " + *gzip_error + ")" : exceptionReason(e.what());
			if (d.entry_index == 0)
				throw InputError(m_path, "not an MRPT rawlog, or corrupt at its start: " + reason);
			// Cut or corrupt: a file cut inside the record has nothing
			// after it.
			char probe;
			RawlogBreak broken;
			broken.kind = !gzip_error && d.file.Read(&probe, 1) == 0 ? RawlogBreakKind::Cut : RawlogBreakKind::Corrupt;
			broken.entry = d.entry_index;
			broken.byte = before;
			broken.reason = reason;
			if (d.on_break == OnRawlogBreak::Throw) throw InputError(m_path, broken.describe());
			d.at_end = true;
			d.broken_at = broken;
			return false;
		}
		const size_t idx = d.entry_index++;
		if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj))
		{
			for (const auto& o : *sf) d.queued.push_back({o, nullptr, idx, true});
		}
		else if (
			auto acts =
				std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj))
		{
			for (size_t i = 0; i < acts->size(); i++)
				d.queued.push_back({nullptr, acts->get(i), idx, true});
		}
		else if (auto o = std::dynamic_pointer_cast<mrpt::obs::CObservation>(obj))
		{
			d.queued.push_back({o, nullptr, idx});
		}
		// Other serializable objects (comments, maps) carry no sensor data.
	}
	item = std::move(d.queued.front());
	d.queued.pop_front();
	return true;
}

const std::optional<RawlogBreak>& RawlogReader::brokenAt() const { return m_impl->broken_at; }

double RawlogReader::progress() const
{
	// The bytes on disk read so far, over the size on disk (for a gz rawlog
	// the uncompressed offset would run ahead of both).
	const double total = double(m_impl->file.getTotalBytesCount());
	if (total <= 0) return 1.0;
	return std::min(1.0, double(m_impl->file.compressedPosition()) / total);
}

}  // namespace placerec
