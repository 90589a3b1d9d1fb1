// The only translation unit of the library that includes OpenVDB (slow to compile).
#include "media/vdb_grid.h"

#include <openvdb/openvdb.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "core/error.h"
#include "core/log.h"

namespace ears {

namespace {

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Bytes of one value of a grid whose descriptor type is `gridType` (e.g. Tree_float_5_4_3),
// or 0 for a type not listed.
uint64_t valueBytes(const std::string& gridType) {
    static const std::pair<const char*, uint64_t> kSizes[] = {
        {"Tree_float_", 4},  {"Tree_double_", 8}, {"Tree_int32_", 4}, {"Tree_int64_", 8},
        {"Tree_bool_", 1},   {"Tree_mask_", 1},   {"Tree_half_", 2},  {"Tree_vec3s_", 12},
        {"Tree_vec3d_", 24}, {"Tree_vec3i_", 12}, {"Tree_uint32_", 4}};
    for (const auto& [prefix, bytes] : kSizes)
        if (gridType.rfind(prefix, 0) == 0) return bytes;
    return 0;
}

// Bytes that each transform map type of OpenVDB's current format writes (math/Maps.h), or
// 0 for one not listed (the frustum map, which the loader refuses anyway).
uint64_t mapBytes(const std::string& mapType) {
    constexpr uint64_t kVec3d = 24;
    if (mapType == "AffineMap" || mapType == "UnitaryMap") return 16 * 8;  // a Mat4d
    if (mapType == "ScaleMap" || mapType == "UniformScaleMap") return 5 * kVec3d;
    if (mapType == "TranslationMap") return kVec3d;
    if (mapType == "ScaleTranslateMap" || mapType == "UniformScaleTranslateMap") return 6 * kVec3d;
    return 0;
}

// Checks the structure OpenVDB trusts before it reads a file: the header (its UUID parsed
// as OpenVDB parses it), the file metadata and every grid descriptor, with each grid's byte
// range inside the file, and for every grid of a known type its metadata, transform and the
// counts of its root node, which must fit the bytes of its topology.
// OpenVDB seeks to and reads from these offsets unchecked: on a truncated file it reads
// uninitialised memory, prints junk or loads an empty grid. Throws InputError naming the
// file and what is wrong. Files that this check cannot follow are refused rather than
// handed to OpenVDB unchecked: format versions before 220 and files written as a stream
// (without grid offsets, whose grids OpenVDB reads at open without any bound; fuzzed
// such files made it allocate gigabytes for a minute before failing).
void validateVdbFile(const std::string& path) {
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) return;  // missing or unreadable: OpenVDB's open gives the message
    std::ifstream in(path, std::ios::binary);
    if (!in) return;
    uint64_t pos = 0;
    const auto fail = [&](const std::string& what) {
        throw InputError(path + ": not a valid OpenVDB file (" + what + " at byte " +
                         std::to_string(pos) + " of " + std::to_string(size) +
                         "; truncated or corrupt?)");
    };
    const auto read = [&](void* dst, uint64_t n, const char* what) {
        if (n > size - pos) fail(std::string("the file ends inside ") + what);
        in.read(static_cast<char*>(dst), std::streamsize(n));
        if (!in) fail(std::string("cannot read ") + what);
        pos += n;
    };
    const auto skip = [&](uint64_t n, const char* what) {
        if (n > size - pos) fail(std::string("the file ends inside ") + what);
        pos += n;
        in.seekg(std::streamoff(pos));
    };
    const auto readU32 = [&](const char* what) {
        uint32_t v = 0;
        read(&v, 4, what);
        return v;
    };
    const auto readI64 = [&](const char* what) {
        int64_t v = 0;
        read(&v, 8, what);
        return v;
    };
    const auto readString = [&](const char* what) {
        const uint32_t n = readU32(what);
        if (n > size - pos) fail(std::string("the file ends inside ") + what);
        std::string s(n, '\0');
        read(s.data(), n, what);
        return s;
    };
    int64_t magic = 0;
    read(&magic, 8, "the header");
    if (magic != int64_t(0x56444220)) fail("no OpenVDB magic number");
    const uint32_t version = readU32("the header");
    if (version < 220)
        fail("format version " + std::to_string(version) +
             ", older than 220 (OpenVDB 1.x); re-save the file with a current OpenVDB");
    skip(8, "the header");  // library major and minor version
    char hasOffsets = 0;
    read(&hasOffsets, 1, "the header");
    if (!hasOffsets)
        fail(
            "a file written as a stream, without grid offsets; re-save it with "
            "openvdb::io::File");
    if (version < 222) skip(1, "the header");  // the file-wide compression flag
    // The UUID, read as OpenVDB reads it (boost's operator>>): 16 hex byte pairs with
    // dashes after the 4th, 6th, 8th and 10th, each character after optional whitespace.
    // A malformed one fails OpenVDB's stream, which then reads uninitialised counts.
    const auto readUuidChar = [&] {
        char c = ' ';
        while (std::isspace(static_cast<unsigned char>(c))) read(&c, 1, "the file's UUID");
        return c;
    };
    for (int byte = 0; byte < 16; ++byte) {
        for (int digit = 0; digit < 2; ++digit)
            if (!std::isxdigit(static_cast<unsigned char>(readUuidChar())))
                fail("a malformed file UUID");
        if ((byte == 3 || byte == 5 || byte == 7 || byte == 9) && readUuidChar() != '-')
            fail("a malformed file UUID");
    }
    // The value of OpenVDB's delayed-load metadata (io::DelayedLoadMetadata, written with
    // every grid), `bytes` long: a leaf count, then a mask of a byte per leaf and optionally
    // a size of 8 bytes per leaf, each either raw or Blosc-compressed behind a size field.
    // OpenVDB allocates what these fields say, decompresses by the Blosc header's own sizes
    // and reads on past `bytes` if they overrun it, so each must agree with the others.
    const auto skipDelayedLoadValue = [&](uint32_t bytes) {
        const char* what = "the delayed-load metadata";
        const uint64_t end = pos + bytes;
        const uint64_t leaves = readU32(what);
        if (leaves > size)
            fail(std::string(what) + " declaring more leaves than the file has bytes");
        const auto skipArray = [&](uint32_t stored, uint64_t elementBytes) {
            if (stored == 0) return skip(leaves * elementBytes, what);
            // A Blosc block: its header holds the uncompressed (bytes 4-7) and the
            // compressed size (bytes 12-15, header included).
            uint8_t header[16];
            if (stored < sizeof header) fail(std::string(what) + " with a truncated Blosc block");
            read(header, sizeof header, what);
            const auto field = [&](int at) {
                uint32_t v = 0;
                std::memcpy(&v, header + at, 4);
                return v;
            };
            if (field(4) != leaves * elementBytes || field(12) != stored)
                fail(std::string(what) + " with a Blosc block whose sizes disagree");
            skip(stored - sizeof header, what);
        };
        skipArray(readU32(what), 1);
        const uint32_t sizes = readU32(what);
        if (sizes != UINT32_MAX) skipArray(sizes, 8);
        if (pos > end) fail(std::string(what) + " longer than its declared size");
        skip(end - pos, what);
    };
    // A metadata map as OpenVDB reads it (MetaMap::readMeta): a value of a registered type
    // other than string is read as that type's size whatever its size field says, so the
    // field must hold that size, else OpenVDB's reading position and ours part (a fuzz
    // finding: OpenVDB then took an int64 value for a string length of 1.7 GB).
    const auto skipMetadata = [&](const char* what) {
        const uint32_t count = readU32(what);
        for (uint32_t i = 0; i < count; ++i) {
            readString(what);
            const std::string type = readString(what);
            const uint32_t bytes = readU32(what);
            if (type == "__delayedload") {
                if (bytes > 0) skipDelayedLoadValue(bytes);
                continue;
            }
            if (type != "string" && openvdb::Metadata::isRegisteredType(type)) {
                const uint32_t expected = openvdb::Metadata::createMetadata(type)->size();
                if (bytes != expected)
                    fail(std::string(what) + " of type " + type + " declaring " +
                         std::to_string(bytes) + " bytes instead of " + std::to_string(expected));
            }
            skip(bytes, what);
        }
    };
    skipMetadata("the file metadata");
    const uint32_t gridCount = readU32("the grid count");
    for (uint32_t i = 0; i < gridCount; ++i) {
        const std::string name = readString("a grid descriptor");
        const std::string type = readString("a grid descriptor");
        const std::string instanceParent = readString("a grid descriptor");
        const int64_t gridPos = readI64("a grid descriptor");
        const int64_t blockPos = readI64("a grid descriptor");
        const int64_t endPos = readI64("a grid descriptor");
        if (gridPos < int64_t(pos) || blockPos < gridPos || endPos < blockPos)
            fail("grid '" + name + "' has inconsistent offsets");
        if (uint64_t(endPos) > size)
            fail("grid '" + name + "' ends at byte " + std::to_string(endPos));
        // Every grid (the one to be read, or the parent of an instance of it, may sit
        // under any name): its root node's tile and child counts must fit the topology
        // bytes before its buffers. OpenVDB loops over them reading past the end (a count
        // of 2^32 tiles took 7 minutes), or allocates a node per child. An instance has
        // no topology of its own, only metadata and a transform.
        if (valueBytes(type) > 0) {
            pos = uint64_t(gridPos);
            in.seekg(std::streamoff(pos));
            if (version >= 222) skip(4, "a grid's compression flags");
            skipMetadata("a grid's metadata");
            const uint64_t transform = mapBytes(readString("a grid transform"));
            if (transform > 0 && instanceParent.empty()) {
                skip(transform, "a grid transform");
                skip(4, "a grid's buffer count");
                skip(valueBytes(type), "a grid's background value");
                const uint64_t tiles = readU32("a grid's root tile count");
                const uint64_t children = readU32("a grid's root child count");
                // A tile is its origin, value and active flag; a child at least its origin.
                const uint64_t least = tiles * (12 + valueBytes(type) + 1) + children * 12;
                if (uint64_t(blockPos) < pos || least > uint64_t(blockPos) - pos)
                    fail("grid '" + name + "' declares " + std::to_string(tiles) +
                         " root tiles and " + std::to_string(children) +
                         " root children, more than its topology holds");
            }
        }
        pos = uint64_t(endPos);
        in.seekg(std::streamoff(pos));
    }
}

// An empty fog-volume FloatGrid (background 0) whose voxel (i, j, k) is centred at
// origin + voxelSize * (i, j, k).
openvdb::FloatGrid::Ptr makeFogGrid(const std::string& name, float voxelSize, const Vec3& origin) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName(name);
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    auto xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    xform->postTranslate(openvdb::Vec3d(origin.x, origin.y, origin.z));
    grid->setTransform(xform);
    return grid;
}

}  // namespace

VdbGrid loadVdbGrid(const std::string& path, const std::string& gridName) {
    initializeOpenVdb();
    validateVdbFile(path);
    openvdb::GridBase::Ptr base;
    try {
        openvdb::io::File file(path);
        file.open(false);  // no delayed loading: the file is read once, here
        if (!file.hasGrid(gridName)) {
            std::string names;
            for (auto it = file.beginName(); it != file.endName(); ++it)
                names += (names.empty() ? "" : ", ") + it.gridName();
            file.close();
            throw InputError(path + ": OpenVDB file has no grid named '" + gridName +
                             "' (grids: " + (names.empty() ? "none" : names) + ")");
        }
        base = file.readGrid(gridName);
        file.close();
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read OpenVDB file: " + e.what());
    }
    if (!base->isType<openvdb::FloatGrid>())
        throw InputError(path + ": OpenVDB grid '" + gridName + "' has type " + base->type() +
                         ", expected a float grid");
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid->transform().isLinear())
        throw InputError(path + ": OpenVDB grid '" + gridName +
                         "' has a non-affine (frustum) transform, which is not supported");
    // The index-to-world matrix; OpenVDB throws for a (nearly) singular one, which a
    // corrupt file can hold (a fuzz finding: the exception escaped the loader).
    openvdb::math::Mat4d m;
    try {
        m = grid->transform().baseMap()->getAffineMap()->getMat4();
    } catch (const std::exception& e) {
        throw InputError(path + ": OpenVDB grid '" + gridName + "' has an unusable transform (" +
                         e.what() + ")");
    }

    VdbGrid out;
    // Active tiles (constant regions stored above the leaves) become leaves, so that every
    // non-zero voxel lives in a leaf: the sparse grid copies leaves, one per brick.
    grid->tree().voxelizeActiveTiles();
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (box.empty()) box = openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(0));
    // One voxel of background around the data (lookups fade to zero), and the origin on a
    // multiple of the leaf size so that each leaf is exactly one brick.
    constexpr int kBrick = SparseGrid::kBrick;
    const auto floorToBrick = [](int v) {
        return v >= 0 ? v / kBrick * kBrick : -((-v + kBrick - 1) / kBrick) * kBrick;
    };
    const openvdb::Coord origin(floorToBrick(box.min().x() - 1), floorToBrick(box.min().y() - 1),
                                floorToBrick(box.min().z() - 1));
    const openvdb::Coord last = box.max().offsetBy(1);
    int64_t dims[3];
    for (int a = 0; a < 3; ++a) dims[a] = int64_t(last[a]) - origin[a] + 1;
    if (dims[0] > (1 << 30) || dims[1] > (1 << 30) || dims[2] > (1 << 30))
        throw InputError(path + ": OpenVDB grid '" + gridName + "' has active voxels " +
                         "too far apart to index");
    const float background = grid->background();
    if (background != 0.0f)
        logWarning(path + ": OpenVDB grid '" + gridName + "' has background " +
                   std::to_string(background) + "; space outside its active voxels is " +
                   "treated as empty");

    const openvdb::FloatTree& tree = grid->tree();
    std::vector<SparseGrid::BrickCoord> bricks;
    bricks.reserve(tree.leafCount());
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        if (leaf->isEmpty()) continue;  // no active voxel: background only
        const openvdb::Coord o = leaf->origin() - origin;
        bricks.push_back({o.x() / kBrick, o.y() / kBrick, o.z() / kBrick});
    }
    // Inactive voxels of a leaf hold the background (or junk); only active ones are data.
    const auto fill = [&](const SparseGrid::BrickCoord& b, float* core) {
        const openvdb::Coord leafOrigin = origin.offsetBy(b.x * kBrick, b.y * kBrick, b.z * kBrick);
        const openvdb::FloatTree::LeafNodeType* leaf = tree.probeConstLeaf(leafOrigin);
        if (!leaf) return;
        for (auto v = leaf->cbeginValueOn(); v; ++v) {
            const openvdb::Coord l = v.getCoord() - leafOrigin;
            core[(l.z() * kBrick + l.y()) * kBrick + l.x()] = *v;
        }
    };
    SparseGrid sparse;
    try {
        sparse = SparseGrid(int(dims[0]), int(dims[1]), int(dims[2]), std::move(bricks), fill);
    } catch (const std::invalid_argument& e) {
        throw InputError(path + ": OpenVDB grid '" + gridName + "': " + e.what());
    }
    clampSmallNegatives(sparse.mutablePool(), path + ": grid '" + gridName + "'");
    sparse.updateExtrema();
    // The placed unit cube is the data's box plus the padding voxel.
    const openvdb::Coord first = box.min().offsetBy(-1);
    int windowLo[3], windowHi[3];
    for (int a = 0; a < 3; ++a) {
        windowLo[a] = first[a] - origin[a];
        windowHi[a] = int(dims[a] - 1);
    }
    sparse.setWindow(windowLo, windowHi);
    out.activeVoxels = size_t(grid->activeVoxelCount());
    const openvdb::Vec3d vs = grid->voxelSize();
    out.voxelSize = float(std::max({vs.x(), vs.y(), vs.z()}));
    grid.reset();  // the tree is no longer needed
    const double denseBytes = double(dims[0]) * double(dims[1]) * double(dims[2]) * 4.0;
    std::ostringstream info;
    info << std::fixed << std::setprecision(1) << path << ": grid '" << gridName
         << "': " << out.activeVoxels << " active voxels in " << sparse.storedBricks()
         << " bricks, " << double(sparse.memoryBytes()) / double(1 << 20) << " MiB (a dense box of "
         << dims[0] << "x" << dims[1] << "x" << dims[2] << " would take "
         << denseBytes / double(1 << 20) << " MiB)";
    logInfo(info.str());
    out.grid = std::make_shared<const SparseGrid>(std::move(sparse));

    // OpenVDB's matrices act on row vectors (p' = p * M); ours act on column vectors.
    Matrix4 indexToWorld;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) indexToWorld.m[r][c] = m(c, r);
    const Vec3 originF(float(first.x()), float(first.y()), float(first.z()));
    const Vec3 extent(float(windowHi[0] - windowLo[0]), float(windowHi[1] - windowLo[1]),
                      float(windowHi[2] - windowLo[2]));
    try {
        out.unitToWorld =
            Transform(indexToWorld) * Transform::translate(originF) * Transform::scale(extent);
    } catch (const std::exception& e) {
        throw InputError(path + ": OpenVDB grid '" + gridName + "' has an unusable transform (" +
                         e.what() + ")");
    }
    return out;
}

void writeVdbGrid(const std::string& path, const DenseGrid& grid, float voxelSize,
                  const Vec3& origin, const std::string& gridName) {
    initializeOpenVdb();
    auto out = makeFogGrid(gridName, voxelSize, origin);
    auto acc = out->getAccessor();
    for (int z = 0; z < grid.nz(); ++z)
        for (int y = 0; y < grid.ny(); ++y)
            for (int x = 0; x < grid.nx(); ++x) {
                const float v = grid.voxel(x, y, z).r;
                if (v != 0.0f) acc.setValue(openvdb::Coord(x, y, z), v);
            }
    try {
        openvdb::io::File(path).write({out});
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot write OpenVDB file: " + e.what());
    }
}

size_t writeVdbBricks(const std::string& path, const int res[3], float voxelSize,
                      const Vec3& origin, const VdbBrickFill& fill, const std::string& gridName) {
    initializeOpenVdb();
    using Leaf = openvdb::FloatTree::LeafNodeType;
    constexpr int kBrick = SparseGrid::kBrick;
    const int bricks[3] = {(res[0] + kBrick - 1) / kBrick, (res[1] + kBrick - 1) / kBrick,
                           (res[2] + kBrick - 1) / kBrick};
    // Leaves are made concurrently (one brick slab per task) and handed to the tree after.
    tbb::enumerable_thread_specific<std::vector<Leaf*>> made;
    tbb::parallel_for(tbb::blocked_range<int>(0, bricks[2]), [&](const tbb::blocked_range<int>& r) {
        std::vector<Leaf*>& mine = made.local();
        float values[kBrick * kBrick * kBrick];
        for (int bz = r.begin(); bz != r.end(); ++bz)
            for (int by = 0; by < bricks[1]; ++by)
                for (int bx = 0; bx < bricks[0]; ++bx) {
                    if (!fill({bx, by, bz}, values)) continue;
                    auto* leaf = new Leaf(openvdb::Coord(bx * kBrick, by * kBrick, bz * kBrick),
                                          0.0f, false);
                    for (int i = 0; i < kBrick * kBrick * kBrick; ++i) {
                        if (values[i] == 0.0f) continue;
                        const int x = i % kBrick, y = i / kBrick % kBrick,
                                  z = i / (kBrick * kBrick);
                        leaf->setValueOn(
                            openvdb::Coord(bx * kBrick + x, by * kBrick + y, bz * kBrick + z),
                            values[i]);
                    }
                    mine.push_back(leaf);
                }
    });
    auto out = makeFogGrid(gridName, voxelSize, origin);
    for (std::vector<Leaf*>& leaves : made)
        for (Leaf* leaf : leaves) out->tree().addLeaf(leaf);  // the tree takes ownership
    const size_t active = size_t(out->activeVoxelCount());
    try {
        openvdb::io::File(path).write({out});
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot write OpenVDB file: " + e.what());
    }
    return active;
}

}  // namespace ears
