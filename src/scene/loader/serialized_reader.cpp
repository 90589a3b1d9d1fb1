// Mitsuba's `.serialized` meshes: per mesh a u16 magic 0x041C and a u16 version (3 or 4),
// then a zlib stream holding flags, (v4) a name, counts, and the vertex and index arrays.
// A file with several meshes ends with a table of mesh offsets and the mesh count. All
// values are little endian, which is also this renderer's only supported host order.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/loader/mesh_io.h"

namespace ears {

namespace {

constexpr uint16_t kMagic = 0x041C;
constexpr uint32_t kHasNormals = 0x0001;
constexpr uint32_t kHasUvs = 0x0002;
constexpr uint32_t kHasColors = 0x0008;
constexpr uint32_t kFaceNormals = 0x0010;
constexpr uint32_t kSinglePrecision = 0x1000;
constexpr uint32_t kDoublePrecision = 0x2000;

template <typename T>
T loadAt(const std::vector<unsigned char>& bytes, size_t offset, const std::string& path) {
    if (offset > bytes.size() || bytes.size() - offset < sizeof(T))
        throw InputError(path + ": serialized file is truncated");
    T v;
    std::memcpy(&v, bytes.data() + offset, sizeof(T));
    return v;
}

std::vector<unsigned char> inflateFrom(const std::vector<unsigned char>& file, size_t offset,
                                       const std::string& path) {
    if (offset > file.size()) throw InputError(path + ": serialized file is truncated");
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) throw InputError(path + ": cannot initialise zlib");
    zs.next_in = const_cast<Bytef*>(file.data() + offset);
    zs.avail_in = static_cast<uInt>(file.size() - offset);
    std::vector<unsigned char> out;
    unsigned char chunk[1 << 16];
    int status = Z_OK;
    while (status != Z_STREAM_END) {
        zs.next_out = chunk;
        zs.avail_out = sizeof(chunk);
        status = inflate(&zs, Z_NO_FLUSH);
        if (status != Z_OK && status != Z_STREAM_END) {
            inflateEnd(&zs);
            throw InputError(path + ": corrupt compressed mesh data (zlib error " +
                             std::to_string(status) + ")");
        }
        out.insert(out.end(), chunk, chunk + (sizeof(chunk) - zs.avail_out));
        if (status == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) {
            inflateEnd(&zs);
            throw InputError(path + ": compressed mesh data ends early");
        }
    }
    inflateEnd(&zs);
    return out;
}

// Sequential reader over the decompressed mesh.
class Cursor {
public:
    Cursor(const std::vector<unsigned char>& data, const std::string& path)
        : data_(data), path_(path) {}
    template <typename T>
    T next() {
        const T v = loadAt<T>(data_, pos_, path_);
        pos_ += sizeof(T);
        return v;
    }
    float nextReal(bool isDouble) { return isDouble ? float(next<double>()) : next<float>(); }
    void skip(size_t n) {
        if (pos_ + n > data_.size()) throw InputError(path_ + ": serialized mesh is truncated");
        pos_ += n;
    }
    std::string nextCString() {
        std::string s;
        while (true) {
            const char c = next<char>();
            if (c == 0) return s;
            s += c;
        }
    }

private:
    const std::vector<unsigned char>& data_;
    const std::string& path_;
    size_t pos_ = 0;
};

}  // namespace

MeshData readSerializedMesh(const std::string& path, int index, bool* faceNormals) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open serialized mesh file");
    const std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    if (loadAt<uint16_t>(file, 0, path) != kMagic)
        throw InputError(path + ": not a Mitsuba serialized mesh (bad magic number)");
    const uint16_t firstVersion = loadAt<uint16_t>(file, 2, path);
    if (firstVersion != 3 && firstVersion != 4)
        throw InputError(path + ": unsupported serialized format version " +
                         std::to_string(firstVersion));
    if (index < 0) throw InputError(path + ": negative shape_index");

    size_t offset = 0;
    if (index > 0) {
        if (file.size() < 4) throw InputError(path + ": serialized file is truncated");
        const uint32_t count = loadAt<uint32_t>(file, file.size() - 4, path);
        if (uint32_t(index) >= count)
            throw InputError(path + ": shape_index " + std::to_string(index) +
                             " is out of range (the file holds " + std::to_string(count) +
                             " meshes)");
        const size_t entry = firstVersion == 4 ? 8 : 4;
        if (file.size() < 4 + entry * count)
            throw InputError(path + ": serialized offset table is truncated");
        const size_t tableStart = file.size() - 4 - entry * count;
        const size_t at = tableStart + entry * size_t(index);
        offset = firstVersion == 4 ? size_t(loadAt<uint64_t>(file, at, path))
                                   : size_t(loadAt<uint32_t>(file, at, path));
        if (loadAt<uint16_t>(file, offset, path) != kMagic)
            throw InputError(path + ": bad mesh header at offset " + std::to_string(offset));
    }
    const uint16_t version = loadAt<uint16_t>(file, offset + 2, path);
    if (version != 3 && version != 4)
        throw InputError(path + ": unsupported serialized format version " +
                         std::to_string(version));

    const std::vector<unsigned char> data = inflateFrom(file, offset + 4, path);
    Cursor c(data, path);
    const uint32_t flags = c.next<uint32_t>();
    if (version == 4) c.nextCString();  // the mesh name
    const uint64_t vertexCount = c.next<uint64_t>();
    const uint64_t triangleCount = c.next<uint64_t>();
    if (faceNormals) *faceNormals = (flags & kFaceNormals) != 0;
    const bool isDouble = (flags & kDoublePrecision) != 0;
    if (!isDouble && !(flags & kSinglePrecision))
        throw InputError(path + ": serialized mesh names neither single nor double precision");
    const size_t real = isDouble ? 8 : 4;
    // Reject counts the data cannot hold before allocating anything.
    if (vertexCount * 3 * real > data.size() || triangleCount * 3 * 4 > data.size())
        throw InputError(path + ": serialized mesh counts exceed the data size");

    MeshData mesh;
    mesh.positions.resize(vertexCount);
    for (Vec3& p : mesh.positions) {
        p.x = c.nextReal(isDouble);
        p.y = c.nextReal(isDouble);
        p.z = c.nextReal(isDouble);
    }
    if (flags & kHasNormals) {
        mesh.normals.resize(vertexCount);
        for (Vec3& n : mesh.normals) {
            n.x = c.nextReal(isDouble);
            n.y = c.nextReal(isDouble);
            n.z = c.nextReal(isDouble);
        }
    }
    if (flags & kHasUvs) {
        mesh.uvs.resize(vertexCount);
        for (Vec2& uv : mesh.uvs) {
            uv.x = c.nextReal(isDouble);
            uv.y = c.nextReal(isDouble);
        }
    }
    if (flags & kHasColors) c.skip(size_t(vertexCount) * 3 * real);  // vertex colours unused
    const bool wideIndices = vertexCount > 0xFFFFFFFFull;
    if (wideIndices)
        throw InputError(path + ": meshes with more than 2^32 vertices are not supported");
    mesh.indices.resize(size_t(triangleCount) * 3);
    for (uint32_t& i : mesh.indices) {
        i = c.next<uint32_t>();
        if (i >= vertexCount)
            throw InputError(path + ": triangle refers to vertex " + std::to_string(i) + " of " +
                             std::to_string(vertexCount));
    }
    return mesh;
}

}  // namespace ears
