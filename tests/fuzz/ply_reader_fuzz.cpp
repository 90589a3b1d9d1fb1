// Fuzz target: the PLY reader, ascii and both binary encodings (scene/loader/ply_reader.cpp).
#include "fuzz_input.h"
#include "scene/loader/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".ply");
    ears::fuzz::acceptInputErrors([&] { ears::readPlyMesh(path); });
    return 0;
}
