// Render settings read from the scene file (and overridden on the command line).
#pragma once

#include <string>

#include "scene/pixel_filter.h"

namespace ears {

// Largest film this renderer accepts: 2^28 pixels (16384 x 16384). A film's buffers take
// about 100 bytes per pixel, so this is ~27 GB already; beyond it allocation would fail
// with a bare bad_alloc, or succeed and swap.
inline constexpr long long kMaxFilmPixels = 1LL << 28;

struct FilmSettings {
    int width = 768, height = 576;
    // Crop window in pixels of the full film; cropWidth == 0 means the full film.
    int cropX = 0, cropY = 0, cropWidth = 0, cropHeight = 0;
    // The reconstruction filter; Mitsuba's default (0.6 and 3) when the file names none.
    FilterSettings filter = defaultFilter();
    static FilterSettings defaultFilter() {
        FilterSettings f;
        f.type = "gaussian";
        return f;
    }
    int regionWidth() const { return cropWidth > 0 ? cropWidth : width; }
    int regionHeight() const { return cropHeight > 0 ? cropHeight : height; }
};

struct SamplerSettings {
    int sampleCount = 4;
    unsigned long long seed = 0;
};

struct IntegratorSettings {
    std::string type = "path";  // path | volpath | volpathmis | recursive_path
    int maxDepth = -1;          // Mitsuba semantics: -1 unlimited, 1 = directly visible emitters
    int rrDepth = 5;            // first depth at which classic RR may terminate paths
    std::string rrsStrategy = "classic";
    // "scene.xml:12" where the scene named rrsStrategy (empty: not named), for its error.
    std::string rrsStrategyLocation;
    float budgetSeconds = 0;  // recursive_path's `budget`; 0 = not given
    float splittingMin = 0.05f, splittingMax = 20.0f;
    std::string splittingLocation;  // where the scene set either (empty: not set)
    int outlierRejection = -1;      // -1: 0.001 % of the pixels per pass (10 at 1 Mpx, the paper's)
    bool hideEmitters = false;
    // Mitsuba 0.5's strictNormals: reject light and BSDF directions on which the geometric
    // and the shading normal disagree (no light leaks through smooth-shaded meshes, at the
    // price of darkening near silhouettes). Off by default, as in Mitsuba 3.
    bool strictNormals = false;
    bool typeWasDefaulted = true;  // true when the scene did not name an integrator
};

}  // namespace ears
