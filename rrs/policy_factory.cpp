#include "rrs/policy_factory.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "core/error.h"
#include "core/log.h"
#include "rrs/adrrs_policy.h"
#include "rrs/ears_policy.h"
#include "rrs/per_kind_policy.h"

namespace ears {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// (accepted lower-case name, canonical name)
const std::vector<std::pair<std::string, std::string>>& aliases() {
    static const std::vector<std::pair<std::string, std::string>> table = {
        {"none", "none"},         {"norr", "none"},          {"classic", "classic"},
        {"classicrr", "classic"}, {"classicrra", "classic"}, {"adrr", "adrr"},
        {"adrrs", "adrrs"},       {"ears-rr", "ears-rr"},    {"ear", "ears-rr"},
        {"ears-rrs", "ears-rrs"}, {"ears", "ears-rrs"},
    };
    return table;
}

}  // namespace

std::vector<std::string> rrsPolicyNames() {
    return {"none", "classic", "adrr", "adrrs", "ears-rr", "ears-rrs"};
}

namespace {
std::string canonicalSingleName(const std::string& name) {
    const std::string key = lower(name);
    for (const auto& [alias, canonical] : aliases())
        if (alias == key) return canonical;
    throw InputError("unknown RRS method '" + name +
                     "'; expected one of none, classic, adrr, adrrs, ears-rr, ears-rrs "
                     "(or the EARS authors' noRR, classicRR, classicRRA, ADRR, ADRRS, EAR, "
                     "EARS; case-insensitive), or a pair surface/medium such as "
                     "classic/ears-rrs");
}

// "S/M" split at its one slash; a name without one is both.
std::pair<std::string, std::string> splitPerKind(const std::string& name) {
    const size_t slash = name.find('/');
    if (slash == std::string::npos) return {name, name};
    if (name.find('/', slash + 1) != std::string::npos)
        throw InputError("RRS method '" + name +
                         "': a per-kind pair has one '/' (surface/medium), e.g. classic/ears-rrs");
    return {name.substr(0, slash), name.substr(slash + 1)};
}

std::unique_ptr<RrsPolicy> createSingle(const std::string& canonical, const RrsParams& params,
                                        const std::shared_ptr<StatisticsCache>& shared,
                                        bool rebuilds) {
    if (canonical == "none") return std::make_unique<NoRrsPolicy>();
    if (canonical == "classic")
        return std::make_unique<ClassicRrPolicy>(params.rrDepth, params.classicMaxSurvival);
    const bool splitting = canonical == "adrrs" || canonical == "ears-rrs";
    if (canonical == "adrr" || canonical == "adrrs") {
        if (shared) return std::make_unique<AdrrsPolicy>(params, splitting, shared, rebuilds);
        return std::make_unique<AdrrsPolicy>(params, splitting);
    }
    if (shared) return std::make_unique<EarsPolicy>(params, splitting, shared, rebuilds);
    return std::make_unique<EarsPolicy>(params, splitting);
}

bool learnsFromCache(const std::string& canonical) {
    return canonical != "none" && canonical != "classic";
}
}  // namespace

std::string canonicalRrsName(const std::string& name) {
    const auto [surface, medium] = splitPerKind(name);
    return perKindRrsName(canonicalSingleName(surface), canonicalSingleName(medium));
}

std::string perKindRrsName(const std::string& surface, const std::string& medium) {
    return surface == medium ? surface : surface + "/" + medium;
}

std::unique_ptr<RrsPolicy> createRrsPolicy(const std::string& name, const RrsParams& params) {
    const auto [surfaceName, mediumName] = splitPerKind(name);
    for (const std::string& n : {surfaceName, mediumName})
        if (lower(n) == "classicrra")
            logWarning(
                "RRS method 'classicRRA' (classic RR with adaptive sampling): adaptive "
                "sampling is not implemented, using plain classic RR");
    const std::string surface = canonicalSingleName(surfaceName);
    const std::string medium = canonicalSingleName(mediumName);
    if (surface == medium) return createSingle(surface, params, nullptr, true);
    // Two cache-learning methods share one cache, built for what either reads.
    std::shared_ptr<StatisticsCache> shared;
    if (learnsFromCache(surface) && learnsFromCache(medium)) {
        const auto ears = [](const std::string& m) { return m.rfind("ears", 0) == 0; };
        const bool earsDecisions = ears(surface) || ears(medium);
        const bool earsSplitting = surface == "ears-rrs" || medium == "ears-rrs";
        shared =
            std::make_shared<StatisticsCache>(cacheParamsFor(params, earsSplitting, earsDecisions));
    }
    std::unique_ptr<RrsPolicy> s = createSingle(surface, params, shared, true);
    std::unique_ptr<RrsPolicy> m = createSingle(medium, params, shared, false);
    return std::make_unique<PerKindPolicy>(std::move(s), std::move(m));
}

}  // namespace ears
