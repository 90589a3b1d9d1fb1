// Which estimators of direct light an integrator combines. The default, MIS, weights next-
// event estimation (light sampling) against emitters found by BSDF or phase sampling. The
// two single-strategy modes exist to check a renderer against itself: each alone is an
// unbiased estimator of the same image, so an image that changes with the mode points at a
// bug in one strategy (a blocked shadow ray, a wrong pdf), independently of any other
// renderer. Delta lights (point, spot, directional) can only be light-sampled and are
// light-sampled in every mode.
#pragma once

#include <string>

namespace ears {

enum class LightSampling {
    Mis,          // both strategies, MIS-weighted (the default)
    EmitterOnly,  // next-event estimation only; emitters hit by scattering count only
                  // after a delta lobe (or a camera ray), where NEE cannot reach them
    ScatterOnly,  // BSDF / phase sampling only; no shadow rays to non-delta lights
};

// "mis", "nee", "bsdf"; throws InputError naming the valid values otherwise.
LightSampling parseLightSampling(const std::string& name);
const char* lightSamplingName(LightSampling mode);

// Weight of the light-sampling estimate of a non-delta light.
inline float lightSampleWeight(LightSampling mode, float misWeight) {
    return mode == LightSampling::Mis           ? misWeight
           : mode == LightSampling::EmitterOnly ? 1.0f
                                                : 0.0f;
}
// Weight of an emitter found by a non-delta scattering sample.
inline float scatterSampleWeight(LightSampling mode, float misWeight) {
    return mode == LightSampling::Mis           ? misWeight
           : mode == LightSampling::ScatterOnly ? 1.0f
                                                : 0.0f;
}

}  // namespace ears
