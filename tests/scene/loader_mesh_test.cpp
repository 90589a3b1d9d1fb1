// Mesh files written by the test and read back: PLY (ascii, both binary byte orders),
// Mitsuba serialized (v3, v4 with several meshes, single and double precision), OBJ; and
// the built-in rectangle and cube.
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "loader_fixture.h"
#include "scene/loader/mesh_io.h"
#include "scene/mesh_data.h"
#include "scene/scene.h"

namespace ears::test {

namespace {

// Appends the bytes of `v` in the requested byte order.
template <typename T>
void put(std::string& out, T v, bool bigEndian = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian == (std::endian::native == std::endian::little))
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// A unit square in the z = 0 plane as one quad, with normals and uvs.
std::string plyHeader(const std::string& format) {
    return "ply\nformat " + format +
           " 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n"
           "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
           "property float u\nproperty float v\nelement face 1\n"
           "property list uchar int vertex_indices\nend_header\n";
}

const float kQuad[4][8] = {{0, 0, 0, 0, 0, 1, 0, 0},
                           {1, 0, 0, 0, 0, 1, 1, 0},
                           {1, 1, 0, 0, 0, 1, 1, 1},
                           {0, 1, 0, 0, 0, 1, 0, 1}};

std::string binaryPly(bool bigEndian) {
    std::string s = plyHeader(bigEndian ? "binary_big_endian" : "binary_little_endian");
    for (const auto& v : kQuad) {
        put(s, v[0], bigEndian);
        put(s, v[1], bigEndian);
        put(s, double(v[2]), bigEndian);
        for (int k = 3; k < 8; ++k) put(s, v[k], bigEndian);
    }
    put(s, uint8_t(4), bigEndian);
    for (int32_t i : {0, 1, 2, 3}) put(s, i, bigEndian);
    return s;
}

void expectUnitQuad(const MeshData& m) {
    ASSERT_EQ(m.positions.size(), 4u);
    ASSERT_EQ(m.triangleCount(), 2u);
    ASSERT_EQ(m.normals.size(), 4u);
    ASSERT_EQ(m.uvs.size(), 4u);
    EXPECT_EQ(m.positions[2], Vec3(1, 1, 0));
    EXPECT_EQ(m.normals[3], Vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(m.uvs[1].x, 1.0f);
    EXPECT_FLOAT_EQ(m.uvs[3].y, 1.0f);
    // The fan keeps the polygon's winding: both triangles face +z.
    for (size_t t = 0; t < 2; ++t) {
        const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                   c = m.positions[m.indices[3 * t + 2]];
        EXPECT_GT(cross(b - a, c - a).z, 0.0f);
    }
}

// One mesh record of a serialized file: header, then the zlib-compressed body.
std::string serializedMesh(uint16_t version, bool isDouble, const MeshData& m,
                           uint32_t extraFlags = 0) {
    std::string body;
    const uint32_t flags = 0x0001 | 0x0002 | (isDouble ? 0x2000u : 0x1000u) | extraFlags;
    put(body, flags);
    if (version == 4) body += std::string("mesh") + '\0';
    put(body, uint64_t(m.positions.size()));
    put(body, uint64_t(m.triangleCount()));
    const auto real = [&](float v) {
        if (isDouble)
            put(body, double(v));
        else
            put(body, v);
    };
    for (const Vec3& p : m.positions) real(p.x), real(p.y), real(p.z);
    for (const Vec3& n : m.normals) real(n.x), real(n.y), real(n.z);
    for (const Vec2& uv : m.uvs) real(uv.x), real(uv.y);
    for (uint32_t i : m.indices) put(body, i);
    uLongf size = compressBound(uLong(body.size()));
    std::string packed(size, '\0');
    compress(reinterpret_cast<Bytef*>(packed.data()), &size,
             reinterpret_cast<const Bytef*>(body.data()), uLong(body.size()));
    packed.resize(size);
    std::string out;
    put(out, uint16_t(0x041C));
    put(out, version);
    return out + packed;
}

MeshData triangleAt(float z) {
    MeshData m;
    m.positions = {{0, 0, z}, {2, 0, z}, {0, 2, z}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.uvs = {{0, 0}, {1, 0}, {0, 1}};
    m.indices = {0, 1, 2};
    return m;
}

}  // namespace

TEST_F(LoaderTest, PlyAsciiAndBinaryRoundTrip) {
    std::string ascii = plyHeader("ascii");
    for (const auto& v : kQuad) {
        for (float x : v) ascii += std::to_string(x) + " ";
        ascii += "\n";
    }
    ascii += "4 0 1 2 3\n";
    expectUnitQuad(readPlyMesh(write("a.ply", ascii)));
    expectUnitQuad(readPlyMesh(write("le.ply", binaryPly(false))));
    expectUnitQuad(readPlyMesh(write("be.ply", binaryPly(true))));
    const auto scene = load(R"(<scene version="3.0.0"><shape type="ply">
        <string name="filename" value="be.ply"/></shape></scene>)");
    EXPECT_NEAR(scene->shapes[0]->surfaceArea(), 1.0f, 1e-6f);
}

TEST_F(LoaderTest, PlyTruncatedDataIsAnError) {
    std::string data = binaryPly(false);
    data.resize(data.size() - 3);
    const std::string p = write("cut.ply", data);
    try {
        readPlyMesh(p);
        ADD_FAILURE() << "a truncated PLY must not load";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.ply"), std::string::npos) << e.what();
    }
}

TEST_F(LoaderTest, SerializedRoundTripWithSeveralMeshes) {
    // v4 file with three meshes (the middle one in double precision) and its offset table.
    std::string file;
    std::vector<uint64_t> offsets;
    for (int k = 0; k < 3; ++k) {
        offsets.push_back(file.size());
        file += serializedMesh(4, k == 1, triangleAt(float(k)));
    }
    for (uint64_t o : offsets) put(file, o);
    put(file, uint32_t(3));
    const std::string p = write("m.serialized", file);
    for (int k = 0; k < 3; ++k) {
        const MeshData m = readSerializedMesh(p, k);
        ASSERT_EQ(m.positions.size(), 3u);
        EXPECT_EQ(m.positions[1], Vec3(2, 0, float(k)));
        EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
        EXPECT_EQ(m.uvs[2].y, 1.0f);
        EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));
    }
    EXPECT_THROW(readSerializedMesh(p, 3), InputError);
    const auto scene = load(R"(<scene version="0.5.0"><shape type="serialized">
        <string name="filename" value="m.serialized"/>
        <integer name="shapeIndex" value="2"/></shape></scene>)");
    EXPECT_NEAR(scene->shapes[0]->bounds().lo.z, 2.0f, 1e-6f);
    EXPECT_NEAR(scene->shapes[0]->surfaceArea(), 2.0f, 1e-5f);

    // Version 3: no name, 32-bit offsets; this one asks for face normals (flag 0x10).
    std::string v3 = serializedMesh(3, false, triangleAt(5), 0x0010);
    put(v3, uint32_t(0));
    put(v3, uint32_t(1));
    bool faceNormals = false;
    EXPECT_EQ(readSerializedMesh(write("v3.serialized", v3), 0, &faceNormals).positions[0],
              Vec3(0, 0, 5));
    EXPECT_TRUE(faceNormals);
    readSerializedMesh(p, 1, &faceNormals);
    EXPECT_FALSE(faceNormals);
}

TEST_F(LoaderTest, SerializedCorruptDataIsAnError) {
    std::string file = serializedMesh(4, false, triangleAt(0));
    file.resize(file.size() / 2);
    EXPECT_THROW(readSerializedMesh(write("bad.serialized", file), 0), InputError);
    EXPECT_THROW(readSerializedMesh(write("magic.serialized", "not a mesh file"), 0), InputError);
}

TEST_F(LoaderTest, ObjSplitsVerticesAndTriangulates) {
    const std::string p = write("q.obj",
                                "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                "vn 0 0 1\n"
                                "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                                "f 1/5/1 3/3/1 4/4/1\n");
    const MeshData m = readObjMesh(p);
    EXPECT_EQ(m.triangleCount(), 3u);
    // Vertex 1 is used with two different uvs: it is split, the others are shared.
    EXPECT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.uvs.size(), 5u);
    EXPECT_EQ(m.normals.size(), 5u);
    EXPECT_THROW(readObjMesh(path("absent.obj")), InputError);
}

// Issue 12: out-of-range normal and uv indices were read unchecked (garbage normals, exit
// 0), and malformed or non-finite coordinates parsed as 0 or NaN.
// NaN and infinite vertex data in binary PLY files (raw floats) are errors naming the
// file and the vertex, through the shape factory's check of every reader's output.
TEST_F(LoaderTest, NonFinitePlyVerticesAreErrors) {
    std::string ply = plyHeader("binary_little_endian");
    for (int i = 0; i < 4; ++i) {
        put(ply, i == 2 ? std::nanf("") : kQuad[i][0], false);
        put(ply, kQuad[i][1], false);
        put(ply, double(kQuad[i][2]), false);
        for (int k = 3; k < 8; ++k)
            put(ply, i == 3 && k == 6 ? std::numeric_limits<float>::infinity() : kQuad[i][k],
                false);
    }
    put(ply, uint8_t(4), false);
    for (int32_t i : {0, 1, 2, 3}) put(ply, i, false);
    write("nan.ply", ply);
    const std::string e = loadError(R"(<scene version="3.0.0"><shape type="ply">
        <string name="filename" value="nan.ply"/></shape></scene>)");
    EXPECT_NE(e.find("nan.ply"), std::string::npos) << e;
    EXPECT_NE(e.find("position of vertex 2"), std::string::npos) << e;
    EXPECT_NE(e.find("scene.xml:1"), std::string::npos) << e;
}

// The same check covers serialized meshes (double precision here, where a NaN is raw).
TEST_F(LoaderTest, NonFiniteSerializedVerticesAreErrors) {
    MeshData m = triangleAt(0);
    m.positions[1].y = std::nanf("");
    std::string file = serializedMesh(4, true, m);
    put(file, uint64_t(0));
    put(file, uint32_t(1));
    write("nan.serialized", file);
    const std::string e = loadError(R"(<scene version="3.0.0"><shape type="serialized">
        <string name="filename" value="nan.serialized"/></shape></scene>)");
    EXPECT_NE(e.find("nan.serialized"), std::string::npos) << e;
    EXPECT_NE(e.find("position of vertex 1"), std::string::npos) << e;
}

// A referenced file that is a folder or a device says so (it used to be "not found").
TEST_F(LoaderTest, ReferencedFoldersAndDevicesAreNamedAsSuch) {
    const std::string folder = loadError(R"(<scene version="3.0.0"><shape type="obj">
        <string name="filename" value="/tmp"/></shape></scene>)");
    EXPECT_NE(folder.find("/tmp is a folder, expected a file"), std::string::npos) << folder;
    const std::string device = loadError(R"(<scene version="3.0.0"><shape type="cube">
        <bsdf type="diffuse"><texture type="bitmap" name="reflectance">
        <string name="filename" value="/dev/null"/></texture></bsdf></shape></scene>)");
    EXPECT_NE(device.find("/dev/null is not a regular file"), std::string::npos) << device;
}

TEST_F(LoaderTest, ObjBadIndicesAndCoordinatesAreErrors) {
    const auto error = [&](const std::string& name, const std::string& text) {
        try {
            readObjMesh(write(name, text));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string normal = error("n.obj", tri + "vn 0 0 1\nf 1//1 2//5 3//1\n");
    EXPECT_NE(normal.find("missing normal 5"), std::string::npos) << normal;
    const std::string uv = error("t.obj", tri + "vt 0 0\nf 1/1 2/7 3/1\n");
    EXPECT_NE(uv.find("missing texture coordinate 7"), std::string::npos) << uv;
    const std::string word = error("w.obj", "v 0 0 0\nv 0 abc 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(word.find("w.obj:2:"), std::string::npos) << word;
    EXPECT_NE(word.find("'abc'"), std::string::npos) << word;
    const std::string nan = error("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(nan.find("nan.obj:1:"), std::string::npos) << nan;
    EXPECT_TRUE(error("ok.obj", tri + "vn 0 0 1\nf 1//1 2//1 3//1\n").empty());
}

TEST(LoaderBuiltinMeshes, RectangleAndCubeFaceOutwards) {
    const MeshData r = makeRectangleMesh();
    ASSERT_EQ(r.triangleCount(), 2u);
    float area = 0;
    for (size_t t = 0; t < r.triangleCount(); ++t) {
        const Vec3 a = r.positions[r.indices[3 * t]], b = r.positions[r.indices[3 * t + 1]],
                   c = r.positions[r.indices[3 * t + 2]];
        const Vec3 n = cross(b - a, c - a);
        EXPECT_GT(n.z, 0.0f);
        area += 0.5f * length(n);
    }
    EXPECT_FLOAT_EQ(area, 4.0f);
    EXPECT_EQ(r.uvs[0].x, 0.0f);
    EXPECT_EQ(r.uvs[2].y, 1.0f);

    const MeshData c = makeCubeMesh();
    ASSERT_EQ(c.triangleCount(), 12u);
    area = 0;
    for (size_t t = 0; t < c.triangleCount(); ++t) {
        const Vec3 a = c.positions[c.indices[3 * t]], b = c.positions[c.indices[3 * t + 1]],
                   d = c.positions[c.indices[3 * t + 2]];
        const Vec3 n = cross(b - a, d - a);
        const Vec3 centroid = (a + b + d) / 3.0f;
        EXPECT_GT(dot(n, centroid), 0.0f) << "triangle " << t << " faces inwards";
        EXPECT_GT(dot(c.normals[c.indices[3 * t]], n), 0.0f);
        area += 0.5f * length(n);
        for (const Vec3& p : {a, b, d})
            EXPECT_FLOAT_EQ(maxComponent(Vec3(std::fabs(p.x), std::fabs(p.y), std::fabs(p.z))),
                            1.0f);
    }
    EXPECT_FLOAT_EQ(area, 24.0f);
    for (const Vec2& uv : c.uvs) {
        EXPECT_GE(uv.x, 0.0f);
        EXPECT_LE(uv.y, 1.0f);
    }
}

}  // namespace ears::test
