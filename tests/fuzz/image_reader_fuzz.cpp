// Fuzz target: the bitmap reader, EXR through OpenEXR and PNG through stb_image
// (core/image.cpp). The first input byte picks the format, so one corpus holds both.
// Images of more than 2^16 pixels are refused from the header (readImage's limit, lowered
// from its 2^30 default): mutated headers mostly declare huge images, and filling
// gigabytes for each would hold the fuzzer at a few executions per second without reaching
// any decoder code that a 256 x 256 image does not.
#include "core/image.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const std::string path =
        ears::fuzz::writeScratch(data + 1, size - 1, (data[0] & 1) ? ".exr" : ".png");
    ears::fuzz::acceptInputErrors(
        [&] { ears::readImage(path, (data[0] & 2) != 0, int64_t(1) << 16); });
    return 0;
}
