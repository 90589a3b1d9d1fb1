#include "media/volume_grid.h"

namespace ears {

std::shared_ptr<VolumeGrid> VolumeGrid::makeConstant(const Rgb& value) {
    auto v = std::make_shared<VolumeGrid>();
    v->kind = Kind::Constant;
    v->constant = value;
    return v;
}

std::shared_ptr<VolumeGrid> VolumeGrid::makeVol(std::shared_ptr<const DenseGrid> data,
                                                const Bounds3& fileBounds, std::string filename) {
    auto v = std::make_shared<VolumeGrid>();
    v->kind = Kind::Vol;
    v->data = std::move(data);
    v->fileToLocal = Transform::translate(fileBounds.lo) * Transform::scale(fileBounds.extent());
    v->filename = std::move(filename);
    return v;
}

std::shared_ptr<VolumeGrid> VolumeGrid::makeVdb(std::shared_ptr<const SparseGrid> data,
                                                const Transform& unitToWorld,
                                                std::string filename) {
    auto v = std::make_shared<VolumeGrid>();
    v->kind = Kind::Vdb;
    v->sparse = std::move(data);
    v->fileToLocal = unitToWorld;
    v->filename = std::move(filename);
    return v;
}

GridField VolumeGrid::place(const Transform& mediumToWorld, bool mitsuba3) const {
    if (kind == Kind::Constant || (!data && !sparse)) return GridField::constant(constant);
    GridField field;
    if (kind == Kind::Vdb) {
        field = GridField(sparse, mediumToWorld * toWorld * fileToLocal, SampleLayout::NodeCentred);
    } else {
        const bool useFileBox = useGridBbox.value_or(!mitsuba3);
        const Transform unitToLocal = useFileBox ? fileToLocal : Transform();
        field = GridField(data, mediumToWorld * toWorld * unitToLocal,
                          mitsuba3 ? SampleLayout::CellCentred : SampleLayout::NodeCentred);
    }
    field.setNearest(nearest);
    return field;
}

GridField VolumeGrid::placeBounded(const Transform& mediumToWorld) const {
    if (kind != Kind::Constant) return place(mediumToWorld, true);
    // One cell-centred voxel: its value everywhere inside the unit cube, 0 outside.
    auto voxel = std::make_shared<const DenseGrid>(
        1, 1, 1, 3, std::vector<float>{constant.r, constant.g, constant.b});
    return GridField(voxel, mediumToWorld * toWorld, SampleLayout::CellCentred);
}

}  // namespace ears
