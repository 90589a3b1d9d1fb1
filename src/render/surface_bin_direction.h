// The direction by which the statistics cache bins a surface vertex. At a purely diffuse
// reflector the reflected radiance, and so every statistic the learning methods cache
// (its moments, the cost of a continuation), does not depend on the arriving direction,
// only on the side the path arrives at. Binning such a vertex by the arriving direction
// would only spread one distribution over 16 bins, each with a sixteenth of the samples.
// It is binned by the geometric normal of the side it is reached from instead. A flat wall
// then fills one bin, and differently facing surfaces or the two sides of a thin panel in
// one octree node still keep bins of their own. Every other BSDF is binned by the arriving
// direction, as the EARS authors bin all vertices.
#pragma once

#include "core/vec.h"
#include "scene/bsdf.h"
#include "scene/interaction.h"
#include "scene/shape.h"

namespace ears {

// `arriving`: the direction of the ray that reached the vertex; `ng`: its geometric normal.
inline Vec3 surfaceBinDirection(const Bsdf& bsdf, const Vec3& arriving, const Vec3& ng) {
    if (bsdf.lobes() != (kLobeDiffuse | kLobeReflection)) return arriving;
    return dot(arriving, ng) < 0 ? ng : -ng;
}

inline Vec3 surfaceBinDirection(const SurfaceInteraction& si) {
    return surfaceBinDirection(*si.shape->bsdf, -si.wo, si.ng);
}

}  // namespace ears
