// Fuzz target: Mitsuba's zlib-compressed .serialized mesh reader
// (scene/loader/serialized_reader.cpp), meshes 0 and 1 of the file (the second reaches the
// end-of-file dictionary of mesh offsets).
#include "fuzz_input.h"
#include "scene/loader/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ears::fuzz::writeScratch(data, size, ".serialized");
    for (int index : {0, 1}) {
        bool faceNormals = false;
        ears::fuzz::acceptInputErrors([&] { ears::readSerializedMesh(path, index, &faceNormals); });
    }
    return 0;
}
