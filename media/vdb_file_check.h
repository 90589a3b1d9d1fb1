// A structural check of an OpenVDB file before OpenVDB reads it. OpenVDB trusts the sizes
// and counts a file declares: it seeks to grid offsets unchecked, allocates and loops over
// declared counts, and reads a declared chunk size into a buffer sized for the expected
// one before comparing the two (a heap overflow). This check parses the file as OpenVDB
// will, without allocating what it declares, and refuses what OpenVDB would misread.
#pragma once

#include <string>

namespace ears {

// Checks the header (the UUID parsed as OpenVDB parses it), the file metadata, every grid
// descriptor and its byte range, and for every float grid (Tree_float_5_4_3, as full or
// half floats) its metadata, transform, topology and every data chunk of its tree: each
// chunk's declared size must be the one OpenVDB expects, and a Blosc chunk's own header
// must agree with it. The grid `gridName` must be such a float grid. Format versions
// before 220 and files written as a stream (without grid offsets, whose grids OpenVDB
// reads at open without bounds) are refused, since they cannot be followed. A missing or
// unreadable file passes (OpenVDB's open names the problem). Throws InputError naming
// the file, what is wrong and the byte where it was found.
void checkVdbFile(const std::string& path, const std::string& gridName);

}  // namespace ears
