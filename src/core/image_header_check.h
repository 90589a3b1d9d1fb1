// What an image file's header may declare, checked before a decoder trusts it: the image
// readers (core/image.cpp) call these before any pixel memory is taken, so that a corrupt or
// hostile header is an input error instead of a multi-gigabyte allocation.
#pragma once

#include <cstdint>
#include <string>

namespace ears {

// A declared width and height: both positive, and at most `maxPixels` pixels in all.
// Throws InputError naming `path` and the declared size otherwise.
void checkImageSize(const std::string& path, int64_t width, int64_t height, int64_t maxPixels);

// Walks the header(s) of an EXR file as OpenEXR will read them and throws InputError unless
// every attribute fits in the file, every attribute of a type OpenEXR parses by content
// holds exactly the bytes its size field declares (else OpenEXR's reading position and ours
// would part), and every data window passes checkImageSize.
void checkExrHeaders(const std::string& path, int64_t maxPixels);

}  // namespace ears
