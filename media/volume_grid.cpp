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

std::shared_ptr<VolumeGrid> VolumeGrid::makeVdb(std::shared_ptr<const DenseGrid> data,
                                                const Transform& unitToWorld,
                                                std::string filename) {
    auto v = std::make_shared<VolumeGrid>();
    v->kind = Kind::Vdb;
    v->data = std::move(data);
    v->fileToLocal = unitToWorld;
    v->filename = std::move(filename);
    return v;
}

GridField VolumeGrid::place(const Transform& mediumToWorld, bool mitsuba3) const {
    if (kind == Kind::Constant || !data) return GridField::constant(constant);
    if (kind == Kind::Vdb)
        return GridField(data, mediumToWorld * toWorld * fileToLocal, SampleLayout::NodeCentred);
    const bool useFileBox = useGridBbox.value_or(!mitsuba3);
    const Transform unitToLocal = useFileBox ? fileToLocal : Transform();
    return GridField(data, mediumToWorld * toWorld * unitToLocal,
                     mitsuba3 ? SampleLayout::CellCentred : SampleLayout::NodeCentred);
}

}  // namespace ears
