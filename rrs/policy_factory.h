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
// A name "S/M" is a method per vertex kind: S at surface vertices, M at medium vertices
// (rrs/per_kind_policy.h); "M/M" is the same as "M".
std::unique_ptr<RrsPolicy> createRrsPolicy(const std::string& name, const RrsParams& params);

// The project's canonical name for an accepted name ("EARS" -> "ears-rrs", "classic/EARS"
// -> "classic/ears-rrs", "adrrs/adrrs" -> "adrrs"); throws like createRrsPolicy for unknown
// names.
std::string canonicalRrsName(const std::string& name);

// The method name of a surface method and a medium method ("S/M", or "S" when they agree).
std::string perKindRrsName(const std::string& surface, const std::string& medium);

// The canonical names, in order of increasing sophistication.
std::vector<std::string> rrsPolicyNames();

}  // namespace ears
