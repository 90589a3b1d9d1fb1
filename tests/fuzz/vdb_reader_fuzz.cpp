// Fuzz target: OpenVDB grid loading with the project's validation in front of OpenVDB's
// own reader (media/vdb_grid.cpp). OpenVDB allocates block sizes read from the file, so the
// target's allocations throw std::bad_alloc on failure as in a normal build, instead of
// ASan's fatal out-of-memory report (throwing_allocation.h).
#include "fuzz_input.h"
#include "media/vdb_grid.h"
#include "throwing_allocation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".vdb");
    // Active tiles up to 2^16 voxels (128 leaves' worth): the renderer's bound of 2^30
    // admits 10-KB inputs that take 40 s and 4 GB to load, correctly, and at 2^22 (two of
    // the largest internal tiles) the fuzzer favoured inputs that took 5 s each.
    ears::fuzz::acceptInputErrors([&] { ears::loadVdbGrid(path, "density", uint64_t(1) << 16); });
    return 0;
}
