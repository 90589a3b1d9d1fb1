// Integrators specialised on the concrete RRS policy. An integrator asks its policy at
// every scattering vertex for a slot, a factor and a splat; through the RrsPolicy vtable
// those are three indirect calls that cannot be inlined. Instantiated on a final policy
// class, the compiler calls them directly and inlines the small ones. Policies other than
// the built-in ones (a test's, say) get the generic instantiation on RrsPolicy.
#pragma once

#include <memory>

#include "render/integrator.h"
#include "rrs/adrrs_policy.h"
#include "rrs/ears_policy.h"
#include "rrs/per_kind_policy.h"
#include "rrs/policy.h"

namespace ears {

// IntegratorT<P> must be constructible from (const Scene&, P&, const Settings&).
template <template <class> class IntegratorT, class Settings>
std::unique_ptr<Integrator> makeSpecialisedIntegrator(const Scene& scene, RrsPolicy& policy,
                                                      const Settings& settings) {
    if (auto* p = dynamic_cast<EarsPolicy*>(&policy))
        return std::make_unique<IntegratorT<EarsPolicy>>(scene, *p, settings);
    if (auto* p = dynamic_cast<AdrrsPolicy*>(&policy))
        return std::make_unique<IntegratorT<AdrrsPolicy>>(scene, *p, settings);
    if (auto* p = dynamic_cast<ClassicRrPolicy*>(&policy))
        return std::make_unique<IntegratorT<ClassicRrPolicy>>(scene, *p, settings);
    if (auto* p = dynamic_cast<NoRrsPolicy*>(&policy))
        return std::make_unique<IntegratorT<NoRrsPolicy>>(scene, *p, settings);
    if (auto* p = dynamic_cast<PerKindPolicy*>(&policy))
        return std::make_unique<IntegratorT<PerKindPolicy>>(scene, *p, settings);
    return std::make_unique<IntegratorT<RrsPolicy>>(scene, policy, settings);
}

}  // namespace ears
