/* Multi-sensor place recognition (placerec). */
#pragma once
// Private to the library: the PCD header checked before PCL reads a file.

#include <string>

namespace placerec
{
/** Refuses (InputError naming the file) a PCD file whose header PCL could
 * misread into memory it does not own. PCL allocates its points while it
 * reads the header and writes them by the layout it has at the end, and
 * it reads headers loosely (found by fuzzing): it takes a line for a
 * keyword when its first letters are the keyword (`SIZE0` is `SIZE`),
 * reads on past DATA while the lines look like header lines, sizes its
 * buffer at POINTS from the fields sized so far, and keeps a field's type
 * from one SIZE line while a later one moves its offset. So the header
 * must be as the PCD format defines it: the keywords in their order
 * (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS,
 * DATA; VERSION, COUNT, WIDTH, HEIGHT and VIEWPOINT optional), each once,
 * one value per field, sizes and types that go together, WIDTH x HEIGHT =
 * POINTS, nothing after DATA's line that PCL would read as a header line,
 * and no more data declared than the file could hold (128 times its size:
 * LZF-compressed data expands less than that). */
void checkPcdHeader(const std::string& path);

}  // namespace placerec
