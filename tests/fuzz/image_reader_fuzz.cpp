// Fuzz target: the bitmap reader, EXR through OpenEXR and PNG through stb_image
// (core/image.cpp). The first input byte picks the format, so one corpus holds both.
#include "core/image.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const std::string path =
        ears::fuzz::writeScratch(data + 1, size - 1, (data[0] & 1) ? ".exr" : ".png");
    ears::fuzz::acceptInputErrors([&] { ears::readImage(path, (data[0] & 2) != 0); });
    return 0;
}
