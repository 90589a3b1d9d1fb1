// Named indices of refraction: dielectrics (real IOR) and conductors (complex IOR as linear
// RGB eta and k).
#pragma once

#include <optional>
#include <string>

#include "core/rgb.h"

namespace ears {

// Mitsuba's dielectric names ("bk7", "water", "air", ...; case-insensitive) plus "glass"
// (= bk7). Empty when unknown.
std::optional<float> lookupDielectricIor(const std::string& name);
// Comma-separated list of the known dielectric names, for error messages.
std::string knownDielectricIorNames();

struct ComplexIor {
    Rgb eta;
    Rgb k;
};

// Conductor presets by Mitsuba's names ("Au", "Cu", ...; case-sensitive like Mitsuba).
// "none" is not in the table: it means a perfect mirror, handled by the conductor itself.
std::optional<ComplexIor> lookupConductorIor(const std::string& name);
std::string knownConductorNames();

}  // namespace ears
