// The translation unit of the library that reads and writes grids through OpenVDB (slow
// to compile); media/vdb_file_check.cpp uses only its metadata registry.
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
#include "media/vdb_file_check.h"

namespace ears {

namespace {

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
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

VdbGrid loadVdbGrid(const std::string& path, const std::string& gridName,
                    uint64_t maxActiveTileVoxels) {
    initializeOpenVdb();
    checkVdbFile(path, gridName);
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
    // non-zero voxel lives in a leaf: the sparse grid copies leaves, one per brick. A tile
    // is a few bytes in the file and up to 4096^3 voxels in memory (a fuzzed file of 10 KB
    // took 23 GB before the kernel killed the renderer), so their voxels are bounded first.
    uint64_t tileVoxels = 0;
    auto tile = grid->tree().cbeginValueOn();
    tile.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);  // above the leaves
    // Stops once past the bound, so the sum cannot wrap (a root tile is 2^36 voxels).
    for (; tile && tileVoxels <= maxActiveTileVoxels; ++tile) tileVoxels += tile.getVoxelCount();
    if (tileVoxels > maxActiveTileVoxels)
        throw InputError(path + ": OpenVDB grid '" + gridName + "' has active tiles of more than " +
                         std::to_string(maxActiveTileVoxels) +
                         " voxels, the most supported (tiles are stored as voxels)");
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
    // An empty grid (or one whose active voxels are all zero) is most likely a wrong grid
    // name or an unbaked file: as a density, the medium renders as if it were absent.
    if (out.activeVoxels == 0)
        logWarning(path + ": OpenVDB grid '" + gridName +
                   "' has no active voxels: it is zero everywhere (as a density, an empty "
                   "medium)");
    else if (!(sparse.maxValue() > 0.0f))
        logWarning(path + ": OpenVDB grid '" + gridName +
                   "' holds no value above 0: it is zero everywhere (as a density, an empty "
                   "medium)");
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
