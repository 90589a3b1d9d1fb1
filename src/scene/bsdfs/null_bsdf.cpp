#include "scene/bsdfs/null_bsdf.h"

namespace ears {

std::optional<BsdfSample> NullBsdf::sample(const BsdfQuery&, const Vec3& wo, float, Vec2) const {
    BsdfSample s;
    s.wi = -wo;
    s.weight = Rgb(1.0f);
    s.pdf = 1.0f;
    s.eta = 1.0f;
    s.lobe = kLobeNull | kLobeDelta | kLobeTransmission;
    return s;
}

}  // namespace ears
