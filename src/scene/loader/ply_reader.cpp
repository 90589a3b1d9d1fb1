#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/loader/mesh_io.h"

namespace ears {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parsePlyType(const std::string& s, PlyType& t) {
    if (s == "char" || s == "int8")
        t = PlyType::Int8;
    else if (s == "uchar" || s == "uint8")
        t = PlyType::UInt8;
    else if (s == "short" || s == "int16")
        t = PlyType::Int16;
    else if (s == "ushort" || s == "uint16")
        t = PlyType::UInt16;
    else if (s == "int" || s == "int32")
        t = PlyType::Int32;
    else if (s == "uint" || s == "uint32")
        t = PlyType::UInt32;
    else if (s == "float" || s == "float32")
        t = PlyType::Float32;
    else if (s == "double" || s == "float64")
        t = PlyType::Float64;
    else
        return false;
    return true;
}

size_t sizeOf(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 0;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool isList = false;
    PlyType countType = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    size_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

// Reads scalar values in the file's encoding, converted to double.
class PlyValueReader {
public:
    PlyValueReader(std::istream& in, PlyFormat format, const std::string& path)
        : in_(in), format_(format), path_(path) {}

    double read(PlyType type) {
        if (format_ == PlyFormat::Ascii) {
            double v = 0;
            if (!(in_ >> v)) throw InputError(path_ + ": PLY data ends early or is malformed");
            return v;
        }
        unsigned char bytes[8];
        const size_t n = sizeOf(type);
        if (!in_.read(reinterpret_cast<char*>(bytes), std::streamsize(n)))
            throw InputError(path_ + ": PLY data ends early");
        const bool fileLittle = format_ == PlyFormat::BinaryLittle;
        if (fileLittle != (std::endian::native == std::endian::little))
            for (size_t i = 0; i < n / 2; ++i) std::swap(bytes[i], bytes[n - 1 - i]);
        switch (type) {
            case PlyType::Int8:
                return double(int8_t(bytes[0]));
            case PlyType::UInt8:
                return double(bytes[0]);
            case PlyType::Int16:
                return double(load<int16_t>(bytes));
            case PlyType::UInt16:
                return double(load<uint16_t>(bytes));
            case PlyType::Int32:
                return double(load<int32_t>(bytes));
            case PlyType::UInt32:
                return double(load<uint32_t>(bytes));
            case PlyType::Float32:
                return double(load<float>(bytes));
            case PlyType::Float64:
                return load<double>(bytes);
        }
        return 0;
    }

private:
    template <typename T>
    static T load(const unsigned char* bytes) {
        T v;
        std::memcpy(&v, bytes, sizeof(T));
        return v;
    }
    std::istream& in_;
    PlyFormat format_;
    const std::string& path_;
};

int findProperty(const PlyElement& e, std::initializer_list<const char*> names) {
    for (const char* n : names)
        for (size_t i = 0; i < e.properties.size(); ++i)
            if (e.properties[i].name == n && !e.properties[i].isList) return int(i);
    return -1;
}

}  // namespace

MeshData readPlyMesh(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open PLY file");
    std::string line;
    std::getline(in, line);
    if (line.rfind("ply", 0) != 0) throw InputError(path + ": not a PLY file (no 'ply' magic)");

    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    bool sawFormat = false;
    while (true) {
        if (!std::getline(in, line)) throw InputError(path + ": PLY header has no end_header");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "end_header") break;
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            std::string f;
            words >> f;
            if (f == "ascii")
                format = PlyFormat::Ascii;
            else if (f == "binary_little_endian")
                format = PlyFormat::BinaryLittle;
            else if (f == "binary_big_endian")
                format = PlyFormat::BinaryBig;
            else
                throw InputError(path + ": unknown PLY format '" + f + "'");
            sawFormat = true;
        } else if (keyword == "element") {
            PlyElement e;
            words >> e.name >> e.count;
            if (!words) throw InputError(path + ": malformed PLY line '" + line + "'");
            elements.push_back(e);
        } else if (keyword == "property") {
            if (elements.empty()) throw InputError(path + ": PLY property before any element");
            PlyProperty p;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string countType, itemType;
                words >> countType >> itemType >> p.name;
                p.isList = true;
                if (!parsePlyType(countType, p.countType) || !parsePlyType(itemType, p.type))
                    throw InputError(path + ": unknown PLY type in '" + line + "'");
            } else {
                words >> p.name;
                if (!parsePlyType(type, p.type))
                    throw InputError(path + ": unknown PLY type in '" + line + "'");
            }
            if (p.name.empty()) throw InputError(path + ": malformed PLY line '" + line + "'");
            elements.back().properties.push_back(p);
        } else {
            throw InputError(path + ": unexpected PLY header line '" + line + "'");
        }
    }
    if (!sawFormat) throw InputError(path + ": PLY header has no format line");

    MeshData mesh;
    PlyValueReader reader(in, format, path);
    std::vector<double> values;
    for (const PlyElement& e : elements) {
        const bool isVertex = e.name == "vertex";
        const bool isFace = e.name == "face";
        const int ix = findProperty(e, {"x"}), iy = findProperty(e, {"y"}),
                  iz = findProperty(e, {"z"});
        const int inx = findProperty(e, {"nx"}), iny = findProperty(e, {"ny"}),
                  inz = findProperty(e, {"nz"});
        const int iu = findProperty(e, {"u", "s", "texture_u", "texture_s"});
        const int iv = findProperty(e, {"v", "t", "texture_v", "texture_t"});
        if (isVertex && (ix < 0 || iy < 0 || iz < 0))
            throw InputError(path + ": PLY vertices have no x, y, z properties");
        const bool hasNormals = inx >= 0 && iny >= 0 && inz >= 0;
        const bool hasUvs = iu >= 0 && iv >= 0;
        values.resize(e.properties.size());
        // An element without properties occupies no bytes however large its count: skip it
        // rather than loop that many times over nothing.
        if (e.properties.empty()) continue;
        for (size_t n = 0; n < e.count; ++n) {
            std::vector<uint32_t> polygon;
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const PlyProperty& p = e.properties[k];
                if (!p.isList) {
                    values[k] = reader.read(p.type);
                    continue;
                }
                const double count = reader.read(p.countType);
                // Also refuses NaN and counts no real list has (a corrupt length would
                // otherwise make the loop below read for ever or overflow size_t).
                if (!(count >= 0 && count < 4294967296.0))
                    throw InputError(path + ": PLY list length " + std::to_string(count) +
                                     " is out of range");
                const bool isIndices =
                    isFace && (p.name == "vertex_indices" || p.name == "vertex_index");
                for (size_t j = 0; j < size_t(count); ++j) {
                    const double idx = reader.read(p.type);
                    if (isIndices) {
                        if (!(idx >= 0 && idx < 4294967296.0))
                            throw InputError(path + ": PLY vertex index " + std::to_string(idx) +
                                             " is out of range");
                        polygon.push_back(static_cast<uint32_t>(idx));
                    }
                }
            }
            if (isVertex) {
                mesh.positions.push_back({float(values[size_t(ix)]), float(values[size_t(iy)]),
                                          float(values[size_t(iz)])});
                if (hasNormals)
                    mesh.normals.push_back({float(values[size_t(inx)]), float(values[size_t(iny)]),
                                            float(values[size_t(inz)])});
                if (hasUvs)
                    mesh.uvs.push_back({float(values[size_t(iu)]), float(values[size_t(iv)])});
            } else if (isFace) {
                // Fan triangulation (PLY polygons are convex in practice).
                for (size_t j = 2; j < polygon.size(); ++j) {
                    mesh.indices.push_back(polygon[0]);
                    mesh.indices.push_back(polygon[j - 1]);
                    mesh.indices.push_back(polygon[j]);
                }
            }
        }
    }
    for (uint32_t idx : mesh.indices)
        if (idx >= mesh.positions.size())
            throw InputError(path + ": PLY face refers to vertex " + std::to_string(idx) + " of " +
                             std::to_string(mesh.positions.size()));
    if (mesh.indices.empty()) throw InputError(path + ": the PLY file contains no triangles");
    return mesh;
}

}  // namespace ears
