// BSDF interface. All directions are in the local shading frame (z = shading normal) and
// point away from the surface: `wo` towards the previous vertex (the camera side), `wi`
// towards the next one. Radiance transport only (paths start at the camera).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/rgb.h"
#include "core/vec.h"

namespace ears {

enum BsdfLobe : uint32_t {
    kLobeDiffuse = 1u << 0,
    kLobeGlossy = 1u << 1,
    kLobeDelta = 1u << 2,
    kLobeReflection = 1u << 3,
    kLobeTransmission = 1u << 4,
    kLobeNull = 1u << 5,  // index-matched pass-through (the `null` BSDF)
};

// Where the BSDF is evaluated (for textures).
struct BsdfQuery {
    Vec2 uv;
};

struct BsdfSample {
    Vec3 wi;            // sampled direction, local frame
    Rgb weight;         // eval(wo, wi) / pdf, i.e. f * |cos(wi)| / pdf; for delta lobes the
                        // lobe's weight divided by its selection probability
    float pdf = 0;      // solid-angle density; for delta lobes the discrete probability
    float eta = 1;      // relative IOR crossed (1 for reflection), for radiance scaling/RR
    uint32_t lobe = 0;  // which kind of lobe produced the sample (BsdfLobe bits)
    bool isDelta() const { return (lobe & kLobeDelta) != 0; }
};

class Bsdf {
public:
    virtual ~Bsdf() = default;

    // f(wo, wi) * |cos(wi)|; zero for delta lobes.
    virtual Rgb eval(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const = 0;
    // Solid-angle density of sample() producing wi; zero for delta lobes.
    virtual float pdf(const BsdfQuery& q, const Vec3& wo, const Vec3& wi) const = 0;
    // uLobe picks a component, u the direction within it.
    virtual std::optional<BsdfSample> sample(const BsdfQuery& q, const Vec3& wo, float uLobe,
                                             Vec2 u) const = 0;

    // Union of BsdfLobe bits of all components.
    virtual uint32_t lobes() const = 0;
    // True if some component is not a delta (NEE and EARS apply only then).
    bool hasSmoothComponent() const { return (lobes() & (kLobeDiffuse | kLobeGlossy)) != 0; }
    bool isNull() const { return lobes() == kLobeNull; }
    // Fraction of light that passes straight through along -wo without scattering (the
    // weight of a sampled kLobeNull event times its probability; Mitsuba's
    // eval_null_transmission). Shadow rays through media boundaries are attenuated by it.
    virtual Rgb nullTransmission(const BsdfQuery&, const Vec3&) const {
        return isNull() ? Rgb(1.0f) : Rgb();
    }

    // True if the BSDF depends on the tangent direction (anisotropic roughness): only then
    // must the shading frame follow dp/du, which costs a uv solve at every hit.
    virtual bool isAnisotropic() const { return false; }

    // Diffuse + specular reflectance at q: the "albedo" that classic RR multiplies into
    // the throughput (as the EARS authors' baseline does).
    virtual Rgb albedo(const BsdfQuery& q) const = 0;
};

using BsdfRef = std::shared_ptr<const Bsdf>;

}  // namespace ears
