#include "render/cost_model.h"

#include "core/error.h"

namespace ears {

CostMode parseCostMode(const std::string& name) {
    if (name == "rays") return CostMode::Rays;
    if (name == "work") return CostMode::Work;
    if (name == "time") return CostMode::Time;
    throw InputError("--cost: expected rays, work or time, got '" + name + "'");
}

const char* costModeName(CostMode mode) {
    switch (mode) {
        case CostMode::Work:
            return "work";
        case CostMode::Time:
            return "time";
        default:
            return "rays";
    }
}

}  // namespace ears
