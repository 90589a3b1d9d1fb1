#include "scene/shape.h"

namespace ears {

bool Shape::mayEnterBox(const Bounds3& box, float) const {
    const Bounds3 b = bounds();
    for (int axis = 0; axis < 3; ++axis)
        if (b.hi[axis] < box.lo[axis] || b.lo[axis] > box.hi[axis]) return false;
    return true;
}

bool Shape::addAreaOnBoxFaces(const Bounds3&, float, std::array<double, 6>&) const { return false; }

}  // namespace ears
