#include "rrs/policy_factory.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "core/error.h"
#include "core/log.h"
#include "rrs/adrrs_policy.h"
#include "rrs/ears_policy.h"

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

std::string canonicalRrsName(const std::string& name) {
    const std::string key = lower(name);
    for (const auto& [alias, canonical] : aliases())
        if (alias == key) return canonical;
    throw InputError("unknown RRS method '" + name +
                     "'; expected one of none, classic, adrr, adrrs, ears-rr, ears-rrs "
                     "(or the EARS authors' noRR, classicRR, classicRRA, ADRR, ADRRS, EAR, "
                     "EARS; case-insensitive)");
}

std::unique_ptr<RrsPolicy> createRrsPolicy(const std::string& name, const RrsParams& params) {
    const std::string canonical = canonicalRrsName(name);
    if (lower(name) == "classicrra")
        logWarning(
            "RRS method 'classicRRA' (classic RR with adaptive sampling): adaptive "
            "sampling is not implemented, using plain classic RR");
    if (canonical == "none") return std::make_unique<NoRrsPolicy>();
    if (canonical == "classic")
        return std::make_unique<ClassicRrPolicy>(params.rrDepth, params.classicMaxSurvival);
    if (canonical == "adrr") return std::make_unique<AdrrsPolicy>(params, false);
    if (canonical == "adrrs") return std::make_unique<AdrrsPolicy>(params, true);
    if (canonical == "ears-rr") return std::make_unique<EarsPolicy>(params, false);
    return std::make_unique<EarsPolicy>(params, true);
}

}  // namespace ears
