// The only translation unit of the library that includes OpenVDB (slow to compile).
#include "media/vdb_grid.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <mutex>

#include "core/error.h"
#include "core/log.h"

namespace ears {

namespace {

// Dense conversion beyond this would need gigabytes; such grids want a sparse block array.
constexpr uint64_t kMaxDenseVoxels = uint64_t(1) << 29;

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

VdbGrid loadVdbGrid(const std::string& path, const std::string& gridName) {
    initializeOpenVdb();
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
    const auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid->transform().isLinear())
        throw InputError(path + ": OpenVDB grid '" + gridName +
                         "' has a non-affine (frustum) transform, which is not supported");

    VdbGrid out;
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    if (box.empty()) box = openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(0));
    box.expand(1);  // one voxel of background around the data: lookups fade to zero
    const openvdb::Coord dim = box.dim();
    const uint64_t count = uint64_t(dim.x()) * uint64_t(dim.y()) * uint64_t(dim.z());
    if (count > kMaxDenseVoxels)
        throw InputError(path + ": OpenVDB grid '" + gridName + "' spans " + std::to_string(count) +
                         " voxels, too many to load densely");
    const float background = grid->background();
    if (background != 0.0f)
        logWarning(path + ": OpenVDB grid '" + gridName + "' has background " +
                   std::to_string(background) + "; space outside its active voxels is " +
                   "treated as empty");

    // LayoutXYZ makes x the fastest-varying index, the DenseGrid order.
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, 0.0f);
    openvdb::tools::copyToDense(*grid, dense);
    std::vector<float> data(dense.data(), dense.data() + count);
    // The padding and inactive voxels hold the background; clear it to zero.
    if (background != 0.0f) {
        for (int z = 0; z < dim.z(); ++z)
            for (int y = 0; y < dim.y(); ++y)
                for (int x = 0; x < dim.x(); ++x) {
                    const openvdb::Coord ijk = box.min().offsetBy(x, y, z);
                    if (!grid->tree().isValueOn(ijk))
                        data[(size_t(z) * dim.y() + y) * dim.x() + x] = 0.0f;
                }
    }
    clampSmallNegatives(data, path + ": grid '" + gridName + "'");
    out.grid = std::make_shared<DenseGrid>(dim.x(), dim.y(), dim.z(), 1, std::move(data));

    // OpenVDB's matrices act on row vectors (p' = p * M); ours act on column vectors.
    const openvdb::math::Mat4d m = grid->transform().baseMap()->getAffineMap()->getMat4();
    Matrix4 indexToWorld;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) indexToWorld.m[r][c] = m(c, r);
    const Vec3 origin(float(box.min().x()), float(box.min().y()), float(box.min().z()));
    const Vec3 extent(float(dim.x() - 1), float(dim.y() - 1), float(dim.z() - 1));
    out.unitToWorld =
        Transform(indexToWorld) * Transform::translate(origin) * Transform::scale(extent);
    const openvdb::Vec3d vs = grid->voxelSize();
    out.voxelSize = float(std::max({vs.x(), vs.y(), vs.z()}));
    return out;
}

void writeVdbGrid(const std::string& path, const DenseGrid& grid, float voxelSize,
                  const Vec3& origin, const std::string& gridName) {
    initializeOpenVdb();
    auto out = openvdb::FloatGrid::create(0.0f);
    out->setName(gridName);
    out->setGridClass(openvdb::GRID_FOG_VOLUME);
    auto xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    xform->postTranslate(openvdb::Vec3d(origin.x, origin.y, origin.z));
    out->setTransform(xform);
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

}  // namespace ears
