// Fuzz target: the Mitsuba XML scene loader (scene/loader.cpp and the factories), the
// whole way to a built scene, with `$name` defaults and a -D define. Relative file
// references resolve against the scratch folder, where the target writes three small valid
// files once (`include.xml`, `mesh.obj`, `grid.vol`; tests/fuzz/mitsuba.dict names them)
// so that inputs can reach the include, mesh and volume paths as well as their errors.
#include <filesystem>
#include <fstream>

#include "fuzz_input.h"
#include "scene/loader.h"

namespace {

void writeReferencedFiles(const std::filesystem::path& dir) {
    std::ofstream(dir / "include.xml")
        << "<scene version=\"3.0.0\"><bsdf type=\"diffuse\" id=\"included\"/></scene>\n";
    std::ofstream(dir / "mesh.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
    // A 2x2x2 one-channel .vol grid over the unit cube (media/vol_grid.h's layout).
    std::ofstream vol(dir / "grid.vol", std::ios::binary);
    const char magic[4] = {'V', 'O', 'L', 3};
    vol.write(magic, 4);
    const int32_t header[5] = {1, 2, 2, 2, 1};
    vol.write(reinterpret_cast<const char*>(header), sizeof header);
    const float box[6] = {0, 0, 0, 1, 1, 1};
    vol.write(reinterpret_cast<const char*>(box), sizeof box);
    const float values[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    vol.write(reinterpret_cast<const char*>(values), sizeof values);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const std::filesystem::path d = std::filesystem::path(ears::fuzz::scratchPath(".d"));
        std::filesystem::create_directories(d);
        writeReferencedFiles(d);
        return d.string();
    }();
    const std::string xml(reinterpret_cast<const char*>(data), size);
    ears::LoadOptions options;
    options.defines.emplace("fuzzdefine", std::string(1, '1'));
    options.filmWidth = options.filmHeight = 8;  // large films cost time, not coverage
    ears::fuzz::acceptInputErrors(
        [&] { ears::loadSceneFromString(xml, dir, options, "fuzz.xml"); });
    return 0;
}
