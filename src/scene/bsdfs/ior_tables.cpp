#include "scene/bsdfs/ior_tables.h"

#include <algorithm>
#include <cctype>

namespace ears {

namespace {

struct DielectricEntry {
    const char* name;
    float ior;
};

// Mitsuba's table (values mostly from Hecht, "Optics", 4th ed., 0-20 C at ~589 nm).
constexpr DielectricEntry kDielectrics[] = {
    {"vacuum", 1.0f},
    {"helium", 1.000036f},
    {"hydrogen", 1.000132f},
    {"air", 1.000277f},
    {"carbon dioxide", 1.00045f},
    {"water", 1.3330f},
    {"acetone", 1.36f},
    {"ethanol", 1.361f},
    {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f},
    {"benzene", 1.501f},
    {"silicone oil", 1.52045f},
    {"bromine", 1.661f},
    {"water ice", 1.31f},
    {"fused quartz", 1.458f},
    {"pyrex", 1.470f},
    {"acrylic glass", 1.49f},
    {"polypropylene", 1.49f},
    {"bk7", 1.5046f},
    {"sodium chloride", 1.544f},
    {"amber", 1.55f},
    {"pet", 1.5750f},
    {"diamond", 2.419f},
    {"glass", 1.5046f},  // convenience alias for bk7
};

struct ConductorEntry {
    const char* name;
    ComplexIor ior;
};

// Linear-RGB eta and k per metal as tabulated by Tungsten (Benedikt Bitterli,
// src/core/bsdfs/ComplexIorData.hpp), which integrated the spectral eta/k data that pbrt
// and Mitsuba ship (Palik et al., Handbook of Optical Constants of Solids; Luxpop) against
// the sRGB colour matching functions. Brass (CuZn) and iron are not in that table and are
// therefore not offered.
const ConductorEntry kConductors[] = {
    {"a-C",
     {{2.9440999183f, 2.2271502925f, 1.9681668794f},
      {0.8874329109f, 0.7993216383f, 0.8152862927f}}},
    {"Ag",
     {{0.1552646489f, 0.1167232965f, 0.1383806959f},
      {4.8283433224f, 3.1222459278f, 2.1469504455f}}},
    {"Al",
     {{1.6574599595f, 0.8803689579f, 0.5212287346f},
      {9.2238691996f, 6.2695232477f, 4.8370012281f}}},
    {"Au",
     {{0.1431189557f, 0.3749570432f, 1.4424785571f},
      {3.9831604247f, 2.3857207478f, 1.6032152899f}}},
    {"Be",
     {{4.1850592788f, 3.1850604423f, 2.7840913457f},
      {3.8354398268f, 3.0101260162f, 2.8690088743f}}},
    {"Cr",
     {{4.3696828663f, 2.9167024892f, 1.6547005413f},
      {5.2064337956f, 4.2313645277f, 3.7549467933f}}},
    {"Cu",
     {{0.2004376970f, 0.9240334304f, 1.1022119527f},
      {3.9129485033f, 2.4528477015f, 2.1421879552f}}},
    {"Cu2O",
     {{3.5492833755f, 2.9520622449f, 2.7369202137f},
      {0.1132179294f, 0.1946659670f, 0.6001681264f}}},
    {"CuO",
     {{3.2453822204f, 2.4496293965f, 2.1974114493f},
      {0.5202739621f, 0.5707372756f, 0.7172250613f}}},
    {"Hg",
     {{2.3989314904f, 1.4400254917f, 0.9095512090f},
      {6.3276269444f, 4.3719414152f, 3.4217899270f}}},
    {"Ir",
     {{3.0864098394f, 2.0821938440f, 1.6178866805f},
      {5.5921510077f, 4.0671757150f, 3.2672611269f}}},
    {"K",
     {{0.0640493070f, 0.0464100621f, 0.0381842017f},
      {2.1042155920f, 1.3489364357f, 0.9132113889f}}},
    {"Li",
     {{0.2657871942f, 0.1956102432f, 0.2209198538f},
      {3.5401743407f, 2.3111306542f, 1.6685930000f}}},
    {"Mo",
     {{4.4837010280f, 3.5254578255f, 2.7760769438f},
      {4.1111307988f, 3.4208716252f, 3.1506031404f}}},
    {"Na",
     {{0.0602665320f, 0.0561412435f, 0.0619909494f},
      {3.1792906496f, 2.1124800781f, 1.5790940266f}}},
    {"Nb",
     {{3.4201353595f, 2.7901921379f, 2.3955856658f},
      {3.4413817900f, 2.7376437930f, 2.5799132708f}}},
    {"Ni",
     {{2.3672753521f, 1.6633583302f, 1.4670554172f},
      {4.4988329911f, 3.0501643957f, 2.3454274399f}}},
    {"Rh",
     {{2.5857954933f, 1.8601866068f, 1.5544279524f},
      {6.7822927110f, 4.7029501026f, 3.9760892461f}}},
    {"Ta",
     {{2.0625846607f, 2.3930915569f, 2.6280684948f},
      {2.4080467973f, 1.7413705864f, 1.9470377016f}}},
    {"TiN",
     {{1.6484691607f, 1.1504482522f, 1.3797795097f},
      {3.3684596226f, 1.9434888540f, 1.1020123347f}}},
    {"V",
     {{4.2775126218f, 3.5131538236f, 2.7611257461f},
      {3.4911844504f, 2.8893580874f, 3.1116965117f}}},
    {"W",
     {{4.3707029924f, 3.3002972445f, 2.9982666528f},
      {3.5006778591f, 2.6048652781f, 2.2731930614f}}},
};

std::string toLower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

}  // namespace

std::optional<float> lookupDielectricIor(const std::string& name) {
    const std::string lower = toLower(name);
    for (const auto& e : kDielectrics) {
        if (lower == e.name) return e.ior;
    }
    return std::nullopt;
}

std::string knownDielectricIorNames() {
    std::string out;
    for (const auto& e : kDielectrics) {
        if (!out.empty()) out += ", ";
        out += e.name;
    }
    return out;
}

std::optional<ComplexIor> lookupConductorIor(const std::string& name) {
    for (const auto& e : kConductors) {
        if (name == e.name) return e.ior;
    }
    // Mitsuba's "<name>_palik" presets are other measurements of the same metal; this
    // table has one entry per metal, so they fall back to it.
    const std::string suffix = "_palik";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        return lookupConductorIor(name.substr(0, name.size() - suffix.size()));
    }
    return std::nullopt;
}

std::string knownConductorNames() {
    std::string out = "none";
    for (const auto& e : kConductors) out += std::string(", ") + e.name;
    return out;
}

}  // namespace ears
