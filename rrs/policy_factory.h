// Builds an RRS policy from its name (the CLI's --rrs and the scene's rrsStrategy).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rrs/policy.h"
#include "rrs/rrs_params.h"

namespace ears {

// Accepted names, case-insensitive: none, classic, adrr, adrrs, ears-rr, ears-rrs, and the
// EARS authors' names noRR, classicRR, classicRRA (no adaptive sampling here: plain
// classic, with a warning), ADRR, ADRRS, EAR, EARS. Unknown names throw ears::InputError
// listing the valid ones.
std::unique_ptr<RrsPolicy> createRrsPolicy(const std::string& name, const RrsParams& params);

// The project's canonical name for an accepted name ("EARS" -> "ears-rrs"); throws like
// createRrsPolicy for unknown names.
std::string canonicalRrsName(const std::string& name);

// The canonical names, in order of increasing sophistication.
std::vector<std::string> rrsPolicyNames();

}  // namespace ears
