#include "scene/loader/settings_readers.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/math.h"
#include "scene/loader/value_text.h"

namespace ears {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

bool contains(const std::vector<std::string>& list, const std::string& s) {
    return std::find(list.begin(), list.end(), s) != list.end();
}

// Mitsuba's focal lengths are 35 mm film equivalents ("50mm") measured along the diagonal.
float fovFromFocalLength(const Properties& sensor, const std::string& text) {
    std::string number = text;
    if (number.size() > 2 && number.substr(number.size() - 2) == "mm")
        number = number.substr(0, number.size() - 2);
    const auto f = parseNumber(number);
    if (!f || *f <= 0)
        sensor.failParam("focal_length", "expected a focal length like '50mm', got '" + text + "'");
    const double filmDiagonal = std::sqrt(36.0 * 36.0 + 24.0 * 24.0);
    return float(2.0 * std::atan(filmDiagonal / (2.0 * *f)) * 180.0 / 3.14159265358979323846);
}

}  // namespace

void readSensor(const Properties& sensor, CameraDesc& desc) {
    const std::string& type = sensor.pluginType();
    if (type == "thinlens") {
        sensor.warn("the thin lens is rendered as a pinhole (perspective) camera");
        sensor.getFloat({"aperture_radius", "apertureRadius"}, 0);
        sensor.getFloat({"focus_distance", "focusDistance"}, 0);
    } else if (type != "perspective") {
        sensor.fail("unknown sensor type '" + type + "' (known: perspective, thinlens)");
    }
    if (sensor.has({"fov"})) {
        desc.fovDegrees = sensor.getFloat({"fov"});
        if (sensor.has({"focal_length", "focalLength"}))
            sensor.warn("both fov and focal_length given; fov is used");
        desc.fovAxis = FovAxis::X;
    } else {
        // Mitsuba's default lens is 50mm, measured along the diagonal.
        desc.fovDegrees =
            fovFromFocalLength(sensor, sensor.getString({"focal_length", "focalLength"}, "50mm"));
        desc.fovAxis = FovAxis::Diagonal;
    }
    if (!(desc.fovDegrees > 0 && desc.fovDegrees < 180))
        sensor.failParam("fov", "expected a field of view in (0, 180) degrees");
    if (sensor.has({"fov_axis", "fovAxis"})) {
        const std::string axis = sensor.getString({"fov_axis", "fovAxis"});
        if (axis == "x")
            desc.fovAxis = FovAxis::X;
        else if (axis == "y")
            desc.fovAxis = FovAxis::Y;
        else if (axis == "diagonal")
            desc.fovAxis = FovAxis::Diagonal;
        else if (axis == "smaller")
            desc.fovAxis = FovAxis::Smaller;
        else if (axis == "larger")
            desc.fovAxis = FovAxis::Larger;
        else
            sensor.failParam("fov_axis",
                             "expected x, y, diagonal, smaller or larger, got '" + axis + "'");
    }
    desc.nearClip = sensor.getFloat({"near_clip", "nearClip"}, 1e-2f);
    desc.farClip = sensor.getFloat({"far_clip", "farClip"}, 1e4f);
    if (!(desc.nearClip > 0 && desc.farClip > desc.nearClip))
        sensor.fail("expected 0 < near_clip < far_clip");
    desc.toWorld = sensor.getTransform({"to_world", "toWorld"});
}

void readFilm(const Properties& film, FilmSettings& out) {
    if (film.pluginType() != "hdrfilm")
        film.warn("film type '" + film.pluginType() + "' is treated as hdrfilm");
    out.width = film.getInt({"width"}, 768);
    out.height = film.getInt({"height"}, 576);
    out.cropX = film.getInt({"crop_offset_x", "cropOffsetX"}, 0);
    out.cropY = film.getInt({"crop_offset_y", "cropOffsetY"}, 0);
    out.cropWidth = film.getInt({"crop_width", "cropWidth"}, 0);
    out.cropHeight = film.getInt({"crop_height", "cropHeight"}, 0);
    if (out.width <= 0 || out.height <= 0) film.fail("expected a positive width and height");
    if ((long long)out.width * out.height > kMaxFilmPixels)
        film.fail("the film of " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                  " pixels is larger than the 2^28 (16384 x 16384) supported");
    if (out.cropX < 0 || out.cropY < 0 || out.cropWidth < 0 || out.cropHeight < 0 ||
        out.cropX + out.regionWidth() > out.width || out.cropY + out.regionHeight() > out.height)
        film.fail("the crop window does not fit inside the film");
    // Output-format options: the renderer always writes float EXR, so these are moot.
    film.getString({"pixel_format", "pixelFormat"}, "");
    film.getString({"component_format", "componentFormat"}, "");
    film.getString({"file_format", "fileFormat"}, "");
    film.getBool({"banner"}, false);
    film.getBool({"attach_log", "attachLog"}, false);
    film.getBool({"high_quality_edges", "highQualityEdges"}, false);
}

void readReconstructionFilter(const Properties& rfilter, FilmSettings& out) {
    FilterSettings f;
    f.type = rfilter.pluginType();
    const auto& known = PixelFilter::knownTypes();
    if (std::find(known.begin(), known.end(), f.type) == known.end()) {
        std::string names;
        for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
        rfilter.warn("reconstruction filter '" + f.type + "' is not supported (known: " + names +
                     "); the default gaussian is used");
        out.filter = FilmSettings::defaultFilter();
        return;
    }
    if (f.type == "tent") f.radius = rfilter.getFloat({"radius"}, 1.0f);
    if (f.type == "gaussian") f.stddev = rfilter.getFloat({"stddev"}, 0.5f);
    if (f.type == "mitchell") {
        f.b = rfilter.getFloat({"B", "b"}, 1.0f / 3.0f);
        f.c = rfilter.getFloat({"C", "c"}, 1.0f / 3.0f);
    }
    if (f.type == "lanczos") f.lobes = rfilter.getInt({"lobes"}, 3);
    try {
        (void)PixelFilter(f);
    } catch (const std::invalid_argument& e) {
        rfilter.fail(e.what());
    }
    out.filter = f;
}

void readSampler(const Properties& sampler, SamplerSettings& out) {
    if (sampler.pluginType() != "independent")
        sampler.warn("sampler '" + sampler.pluginType() + "' is treated as independent");
    out.sampleCount = sampler.getInt({"sample_count", "sampleCount"}, 4);
    if (out.sampleCount <= 0) sampler.failParam("sample_count", "expected a positive count");
    const int seed = sampler.getInt({"seed"}, 0);
    if (seed < 0) sampler.failParam("seed", "expected a non-negative seed");
    out.seed = static_cast<unsigned long long>(seed);
    // Options of Mitsuba's other samplers.
    sampler.getInt({"dimension"}, 0);
    sampler.getInt({"scramble"}, 0);
}

const std::vector<std::string>& knownIntegratorTypes() {
    static const std::vector<std::string> types = {"path", "volpath", "volpathmis",
                                                   "recursive_path"};
    return types;
}

bool isIntegratorWrapper(const std::string& type) {
    return type == "moment" || type == "adaptive" || type == "aov";
}

void readIntegrator(const Properties& integrator, IntegratorSettings& out) {
    std::string type = integrator.pluginType();
    int defaultMaxDepth = -1;
    if (type == "direct") {
        // Direct illumination only: a path tracer that stops after one bounce.
        integrator.warn("integrator 'direct' is rendered as 'path' with max_depth 2");
        integrator.getInt({"emitterSamples", "emitter_samples"}, 1);
        integrator.getInt({"bsdfSamples", "bsdf_samples"}, 1);
        type = "path";
        defaultMaxDepth = 2;
    } else if (type == "volpath_simple") {
        integrator.warn("integrator 'volpath_simple' is rendered as 'volpath'");
        type = "volpath";
    } else if (!contains(knownIntegratorTypes(), type)) {
        integrator.fail("unknown integrator type '" + type +
                        "' (known: " + joinNames(knownIntegratorTypes()) + ")");
    }
    out.type = type;
    out.typeWasDefaulted = false;
    out.maxDepth = integrator.getInt({"max_depth", "maxDepth"}, defaultMaxDepth);
    if (out.maxDepth < -1 || out.maxDepth == 0)
        integrator.failParam("max_depth", "expected -1 (unlimited) or a positive depth");
    out.rrDepth = integrator.getInt({"rr_depth", "rrDepth"}, 5);
    if (out.rrDepth < 1) integrator.failParam("rr_depth", "expected a depth >= 1");
    if (integrator.has({"rrsStrategy", "rrs_strategy"}))
        out.rrsStrategyLocation =
            integrator.location().file + ":" + std::to_string(integrator.location().line);
    out.rrsStrategy = integrator.getString({"rrsStrategy", "rrs_strategy"}, out.rrsStrategy);
    // A negative or absurd budget, or a negative rejection count other than the automatic
    // -1, is wrong whatever the command line says. The splitting limits are checked once
    // the command line's have replaced them (rrsParamsFor), since --splitting-min and
    // --splitting-max may mend a scene's.
    out.budgetSeconds = integrator.getFloat({"budget"}, 0.0f);
    if (!(out.budgetSeconds >= 0) || !(out.budgetSeconds <= 1e9f))
        integrator.failParam("budget", "expected seconds from 0 (none) to 1e9");
    out.splittingMin = integrator.getFloat({"splittingMin", "splitting_min"}, out.splittingMin);
    out.splittingMax = integrator.getFloat({"splittingMax", "splitting_max"}, out.splittingMax);
    if (integrator.has({"splittingMin", "splitting_min", "splittingMax", "splitting_max"}))
        out.splittingLocation =
            integrator.location().file + ":" + std::to_string(integrator.location().line);
    out.outlierRejection =
        integrator.getInt({"outlierRejection", "outlier_rejection"}, out.outlierRejection);
    if (out.outlierRejection < -1)
        integrator.failParam("outlierRejection",
                             "expected -1 (0.001 % of the pixels per pass) or a count >= 0");
    out.hideEmitters = integrator.getBool({"hide_emitters", "hideEmitters"}, false);
    out.strictNormals = integrator.getBool({"strictNormals", "strict_normals"}, false);
    // lajolla's stage selector; it has no meaning here.
    integrator.getInt({"version"}, 0);
}

}  // namespace ears
