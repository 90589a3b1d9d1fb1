// Volume data as a scene file describes it (<volume type="gridvolume|constvolume|vdb">),
// before it is placed in the world. createVolume() makes these; a medium places them
// with place() once it knows its own to_world and which Mitsuba dialect applies.
//
// Placement of a .vol grid:
//   Mitsuba 0.5/0.6: the data fills the bounding box stored in the file; the volume's
//     toWorld is applied on top; voxels are node-centred (first/last sample on the faces).
//   Mitsuba 3: use_grid_bbox (default false) chooses between the unit cube and the file's
//     box; to_world is applied on top; voxels are cell-centred. A constvolume fills
//     the unit cube placed by its to_world (see placeBounded).
// OpenVDB grids use the file's index-to-world transform, then the volume's to_world.
// In every case the medium's (or its shape's) to_world is applied last.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/rgb.h"
#include "core/transform.h"
#include "media/dense_grid.h"
#include "media/grid_field.h"

namespace ears {

struct VolumeGrid {
    enum class Kind { Constant, Vol, Vdb };
    Kind kind = Kind::Constant;
    Rgb constant{0.0f};                        // Kind::Constant
    std::shared_ptr<const DenseGrid> data;     // Kind::Vol
    std::shared_ptr<const SparseGrid> sparse;  // Kind::Vdb
    Transform fileToLocal;                     // unit cube of the data -> the file's coordinates
    Transform toWorld;                         // the <volume>'s own to_world / toWorld
    std::optional<bool> useGridBbox;           // .vol only; unset = the dialect's default
    std::string filename;                      // for messages
    bool nearest = false;                      // filter_type="nearest" (default trilinear)

    static std::shared_ptr<VolumeGrid> makeConstant(const Rgb& value);
    // A .vol grid whose data fills `fileBounds` (the box stored in the file).
    static std::shared_ptr<VolumeGrid> makeVol(std::shared_ptr<const DenseGrid> data,
                                               const Bounds3& fileBounds, std::string filename);
    // An OpenVDB grid (node-centred) with the unit-cube-to-VDB-world transform.
    static std::shared_ptr<VolumeGrid> makeVdb(std::shared_ptr<const SparseGrid> data,
                                               const Transform& unitToWorld, std::string filename);
    int channels() const { return data ? data->channels() : (sparse ? 1 : 3); }
    // A world-space field. `mitsuba3` selects the Mitsuba 3 defaults for .vol placement.
    GridField place(const Transform& mediumToWorld, bool mitsuba3) const;
    // Like place(), but a constant is confined to its volume's box (its to_world applied
    // to the unit cube) and zero outside: Mitsuba 3 bounds a heterogeneous medium by the
    // box of its sigma_t volume, constant or not.
    GridField placeBounded(const Transform& mediumToWorld) const;
};

}  // namespace ears
