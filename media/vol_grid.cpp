#include "media/vol_grid.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.h"

namespace ears {

namespace {

[[noreturn]] void volError(const std::string& path, const std::string& what) {
    throw InputError(path + ": invalid .vol grid: " + what);
}

// The format is little-endian; so is every platform this renderer targets, but spell the
// byte order out so a big-endian build would still read it right.
int32_t readInt32(const unsigned char* p) {
    return int32_t(uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) |
                   (uint32_t(p[3]) << 24));
}
float readFloat32(const unsigned char* p) {
    const uint32_t bits = uint32_t(readInt32(p));
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}
void putInt32(std::vector<unsigned char>& out, int32_t v) {
    const uint32_t u = uint32_t(v);
    for (int i = 0; i < 4; ++i) out.push_back((u >> (8 * i)) & 0xff);
}
void putFloat32(std::vector<unsigned char>& out, float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    putInt32(out, int32_t(bits));
}

constexpr size_t kHeaderBytes = 48;

}  // namespace

VolFile readVolFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open .vol grid file");
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                           std::istreambuf_iterator<char>());
    if (bytes.size() < kHeaderBytes)
        volError(path, "file is " + std::to_string(bytes.size()) +
                           " bytes, shorter than the 48-byte header");
    if (bytes[0] != 'V' || bytes[1] != 'O' || bytes[2] != 'L')
        volError(path, "missing the 'VOL' magic bytes");
    if (bytes[3] != 3) volError(path, "version " + std::to_string(bytes[3]) + ", expected 3");
    const int32_t encoding = readInt32(&bytes[4]);
    if (encoding != 1)
        volError(path,
                 "encoding " + std::to_string(encoding) + " is not supported (only 1 = float32)");
    const int32_t res[3] = {readInt32(&bytes[8]), readInt32(&bytes[12]), readInt32(&bytes[16])};
    const int32_t channels = readInt32(&bytes[20]);
    for (int a = 0; a < 3; ++a)
        if (res[a] <= 0 || res[a] > (1 << 16))
            volError(path, "resolution " + std::to_string(res[0]) + " x " + std::to_string(res[1]) +
                               " x " + std::to_string(res[2]) + " is out of range");
    if (channels != 1 && channels != 3)
        volError(path, std::to_string(channels) + " channels, expected 1 or 3");
    VolFile out;
    for (int a = 0; a < 3; ++a) {
        out.bounds.lo[a] = readFloat32(&bytes[24 + 4 * a]);
        out.bounds.hi[a] = readFloat32(&bytes[36 + 4 * a]);
        if (!std::isfinite(out.bounds.lo[a]) || !std::isfinite(out.bounds.hi[a]) ||
            !(out.bounds.hi[a] > out.bounds.lo[a]))
            volError(path, "degenerate or non-finite bounding box");
    }
    const size_t count = size_t(res[0]) * res[1] * res[2] * channels;
    if (bytes.size() < kHeaderBytes + 4 * count)
        volError(path, "truncated: expected " + std::to_string(kHeaderBytes + 4 * count) +
                           " bytes, found " + std::to_string(bytes.size()));
    std::vector<float> data(count);
    for (size_t i = 0; i < count; ++i) data[i] = readFloat32(&bytes[kHeaderBytes + 4 * i]);
    try {
        clampSmallNegatives(data, path);
    } catch (const InputError& e) {
        volError(path, std::string(e.what()).substr(path.size() + 2));
    }
    out.grid = std::make_shared<DenseGrid>(res[0], res[1], res[2], channels, std::move(data));
    return out;
}

void writeVolFile(const std::string& path, const DenseGrid& grid, const Bounds3& bounds) {
    std::vector<unsigned char> out = {'V', 'O', 'L', 3};
    putInt32(out, 1);
    putInt32(out, grid.nx());
    putInt32(out, grid.ny());
    putInt32(out, grid.nz());
    putInt32(out, grid.channels());
    for (int a = 0; a < 3; ++a) putFloat32(out, bounds.lo[a]);
    for (int a = 0; a < 3; ++a) putFloat32(out, bounds.hi[a]);
    for (float v : grid.data()) putFloat32(out, v);
    std::ofstream f(path, std::ios::binary);
    if (!f) throw InputError(path + ": cannot write .vol grid file");
    f.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
    if (!f) throw InputError(path + ": write failed");
}

}  // namespace ears
