// What an RRS policy knows about a scattering vertex when it decides how many
// continuations the vertex gets.
#pragma once

#include <cstdint>

#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

enum class VertexKind { Surface, Medium };

struct VertexContext {
    Vec3 position;
    Vec3 direction;  // world direction of the ray arriving at the vertex (travel direction)
    VertexKind kind = VertexKind::Surface;
    int depth = 1;       // 1 = first vertex seen from the camera
    Rgb throughput;      // absolute path weight from the camera to this vertex, already
                         // divided by the RRS factors of earlier vertices
    Rgb relativeWeight;  // throughput / (pixel estimate + 0.01): EARS' and ADRRS' T
    Rgb albedo;          // diffuse + specular reflectance (surface) or single-scattering
                         // albedo (medium), for classic RR
    bool smooth = true;  // the vertex has a non-delta component (RRS applies only then)
    // Scratch for learning policies: the cache slot factor() looked up, so that record()
    // for the same vertex splats there without a second octree descent (-1: not looked up).
    mutable int64_t cacheSlot = -1;
};

}  // namespace ears
