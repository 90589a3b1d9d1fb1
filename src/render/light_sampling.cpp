#include "render/light_sampling.h"

#include "core/error.h"

namespace ears {

LightSampling parseLightSampling(const std::string& name) {
    if (name == "mis") return LightSampling::Mis;
    if (name == "nee") return LightSampling::EmitterOnly;
    if (name == "bsdf") return LightSampling::ScatterOnly;
    throw InputError("--light-sampling: expected mis, nee or bsdf, got '" + name + "'");
}

const char* lightSamplingName(LightSampling mode) {
    switch (mode) {
        case LightSampling::Mis:
            return "mis";
        case LightSampling::EmitterOnly:
            return "nee";
        case LightSampling::ScatterOnly:
            return "bsdf";
    }
    return "mis";
}

}  // namespace ears
