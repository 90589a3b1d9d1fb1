// What an RRS policy knows about a scattering vertex when it decides how many
// continuations the vertex gets.
#pragma once

#include <cstdint>

#include "core/rgb.h"
#include "core/vec.h"
#include "rrs/direction_bins.h"

namespace ears {

enum class VertexKind { Surface, Medium };

// "surface" or "medium": the kind's name in the JSON and in file names.
inline const char* vertexKindName(VertexKind kind) {
    return kind == VertexKind::Surface ? "surface" : "medium";
}

// A cache slot belongs to one vertex: a copy of a VertexContext is usually made to describe
// another vertex (a changed position or kind), so copies start without a slot and look
// theirs up again.
class CacheSlot {
public:
    CacheSlot() = default;
    CacheSlot(int64_t slot) : slot_(slot) {}  // NOLINT: converts from a slot index
    CacheSlot(const CacheSlot&) {}
    CacheSlot& operator=(const CacheSlot&) {
        slot_ = -1;
        return *this;
    }
    CacheSlot& operator=(int64_t slot) {
        slot_ = slot;
        return *this;
    }
    operator int64_t() const { return slot_; }  // NOLINT: reads as the slot index

private:
    int64_t slot_ = -1;
};

struct VertexContext {
    Vec3 position;
    // What the direction bins bin by: the world direction of the ray arriving at the vertex
    // (travel direction), or a diffuse surface's side normal (render/surface_bin_direction.h).
    Vec3 direction;
    VertexKind kind = VertexKind::Surface;
    int depth = 1;       // 1 = first vertex seen from the camera
    Rgb throughput;      // absolute path weight from the camera to this vertex, already
                         // divided by the RRS factors of earlier vertices
    Rgb relativeWeight;  // throughput x relativeErrorScale(pixel estimate): EARS' and ADRRS' T
    Rgb albedo;          // diffuse + specular reflectance (surface) or single-scattering
                         // albedo (medium), for classic RR
    bool smooth = true;  // the vertex has a non-delta component (RRS applies only then)
    // Bins per axis of the statistics cache's direction histogram at this vertex: 4 at
    // surfaces, the phase function's choice at medium vertices (rrs/direction_bins.h).
    int directionResolution = kSurfaceDirectionResolution;
    // The statistics-cache slot of this vertex, from RrsPolicy::prepareVertex or from the
    // first lookup, so that factor() and record() descend the octree once (-1: unknown).
    mutable CacheSlot cacheSlot;
};

}  // namespace ears
