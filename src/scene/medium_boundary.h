// Which medium a ray is in after crossing a surface (Mitsuba's rule): only shapes that
// declare an interior or exterior medium change it; the others are surfaces inside the
// current medium.
#pragma once

#include "scene/interaction.h"
#include "scene/shape.h"

namespace ears {

class Medium;

// The medium on the far side of `si` for a ray travelling in direction `d`.
inline const Medium* mediumAfterCrossing(const SurfaceInteraction& si, const Vec3& d,
                                         const Medium* current) {
    const Shape& s = *si.shape;
    if (!s.interior && !s.exterior) return current;
    return dot(d, si.ng) > 0 ? s.exterior : s.interior;
}

}  // namespace ears
