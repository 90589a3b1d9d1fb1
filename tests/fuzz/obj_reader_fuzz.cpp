// Fuzz target: the Wavefront OBJ reader (scene/loader/obj_reader.cpp).
#include "fuzz_input.h"
#include "scene/loader/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".obj");
    ears::fuzz::acceptInputErrors([&] { ears::readObjMesh(path); });
    return 0;
}
