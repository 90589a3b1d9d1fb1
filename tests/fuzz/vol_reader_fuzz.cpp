// Fuzz target: Mitsuba's binary .vol grid reader (media/vol_grid.cpp).
#include "fuzz_input.h"
#include "media/vol_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".vol");
    ears::fuzz::acceptInputErrors([&] { ears::readVolFile(path); });
    return 0;
}
