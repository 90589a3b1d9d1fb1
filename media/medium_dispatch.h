// Calls a generic function with the concrete class of a medium. The tracking routines
// (media/tracking.h) are templates on the medium type: given HomogeneousMedium or
// HeterogeneousMedium (both final) the lookup at every tentative collision is a direct,
// inlined call instead of a virtual one, and the type switch happens once per ray segment
// (as pbrt-v4 dispatches its media).
#pragma once

#include <utility>

#include "media/heterogeneous_medium.h"
#include "media/homogeneous_medium.h"
#include "media/medium.h"

namespace ears {

// `f` is called as f(const HomogeneousMedium&) or f(const HeterogeneousMedium&), so it is
// usually a generic lambda; both calls must return the same type.
template <class F>
decltype(auto) visitMedium(const Medium& medium, F&& f) {
    if (medium.kind() == MediumKind::Homogeneous)
        return std::forward<F>(f)(static_cast<const HomogeneousMedium&>(medium));
    return std::forward<F>(f)(static_cast<const HeterogeneousMedium&>(medium));
}

}  // namespace ears
