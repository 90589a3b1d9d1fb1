#include "render/cost_model.h"

#include "core/error.h"

namespace ears {

CostMode parseCostMode(const std::string& name) {
    if (name == "rays") return CostMode::Rays;
    if (name == "work") return CostMode::Work;
    throw InputError("--cost: expected rays or work, got '" + name + "'");
}

const char* costModeName(CostMode mode) { return mode == CostMode::Work ? "work" : "rays"; }

}  // namespace ears
