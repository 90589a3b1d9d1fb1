// Fuzz target: OpenVDB grid loading with the project's validation in front of OpenVDB's
// own reader (media/vdb_grid.cpp).
#include "fuzz_input.h"
#include "media/vdb_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".vdb");
    ears::fuzz::acceptInputErrors([&] { ears::loadVdbGrid(path); });
    return 0;
}
