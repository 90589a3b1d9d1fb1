#include "scene/emitters/envmap_emitter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "scene/emitters/emitter_geometry.h"

namespace ears {

namespace {
constexpr double kPiD = std::numbers::pi;
}  // namespace

EnvMapEmitter::EnvMapEmitter(Image image, float scale, const Transform& toWorld)
    : image_(std::move(image)), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    const int w = image_.width(), h = image_.height();
    if (w < 1 || h < 2)
        throw InputError("envmap: the image must be at least 1 x 2 pixels, got " +
                         std::to_string(w) + " x " + std::to_string(h));
    for (Rgb& c : image_.pixels()) c *= scale;

    rowCos_.resize(size_t(h));
    for (int y = 0; y < h; ++y) rowCos_[size_t(y)] = float(std::cos(kPiD * y / (h - 1)));
    rowCos_.front() = 1.0f;  // exact poles, so the bands tile the sphere
    rowCos_.back() = -1.0f;

    auto luminance = [&](int x, int y) {
        const float l = image_.at(x % w, y).luminance();
        return std::isfinite(l) && l > 0 ? l : 0.0f;
    };
    std::vector<float> bandWeights(size_t(h - 1));
    cells_.reserve(size_t(h - 1));
    rowSolidAngle_.resize(size_t(h - 1));
    double radianceIntegral = 0;
    for (int y = 0; y + 1 < h; ++y) {
        const double cellSolidAngle =
            (2.0 * kPiD / w) * (double(rowCos_[size_t(y)]) - rowCos_[size_t(y) + 1]);
        rowSolidAngle_[size_t(y)] = float(cellSolidAngle);
        std::vector<float> weights(static_cast<size_t>(w));
        for (int x = 0; x < w; ++x) {
            // Mean of the corners = the bilinear function's average over the cell.
            const float meanLum = 0.25f * (luminance(x, y) + luminance(x + 1, y) +
                                           luminance(x, y + 1) + luminance(x + 1, y + 1));
            weights[size_t(x)] = meanLum;  // the band's solid angle enters the marginal
            const Rgb meanRgb = (image_.at(x, y) + image_.at((x + 1) % w, y) + image_.at(x, y + 1) +
                                 image_.at((x + 1) % w, y + 1)) *
                                0.25f;
            radianceIntegral += double(meanRgb.average()) * cellSolidAngle;
        }
        cells_.emplace_back(weights);
        bandWeights[size_t(y)] = float(cells_.back().total() * cellSolidAngle);
    }
    bands_ = Distribution1D(bandWeights);
    meanRadiance_ = float(radianceIntegral / (4.0 * kPiD));
}

void EnvMapEmitter::preprocess(const Vec3& sceneCenter, float sceneRadius) {
    sceneCenter_ = sceneCenter;
    sceneRadius_ = sceneRadius > 0 && std::isfinite(sceneRadius) ? sceneRadius : 1.0f;
}

Rgb EnvMapEmitter::lookup(float s, float t) const {
    const int w = image_.width(), h = image_.height();
    const int x0 = clampValue(int(std::floor(s)), 0, w - 1);
    const int y0 = clampValue(int(std::floor(t)), 0, h - 2);
    const float fx = clampValue(s - float(x0), 0.0f, 1.0f);
    const float fy = clampValue(t - float(y0), 0.0f, 1.0f);
    const int x1 = (x0 + 1) % w;
    const Rgb top = image_.at(x0, y0) * (1 - fx) + image_.at(x1, y0) * fx;
    const Rgb bottom = image_.at(x0, y0 + 1) * (1 - fx) + image_.at(x1, y0 + 1) * fx;
    return top * (1 - fy) + bottom * fy;
}

Vec2 EnvMapEmitter::gridCoordinates(const Vec3& local) const {
    const float w = float(image_.width());
    const float u = std::atan2(local.x, -local.z) * kInvTwoPi;  // in [-1/2, 1/2]
    float s = u * w - 0.5f;                                     // pixel x sits at s = x
    s -= std::floor(s / w) * w;
    if (!(s < w)) s = 0.0f;  // rounding of the wrap
    const float t = safeAcos(local.y) * kInvPi * float(image_.height() - 1);
    return {s, t};
}

float EnvMapEmitter::cellPdf(size_t row, size_t col) const {
    return bands_.pmf(row) * cells_[row].pmf(col) / rowSolidAngle_[row];
}

Rgb EnvMapEmitter::radianceEscaped(const Vec3& d) const {
    const Vec3 local = normalize(toLocal_.applyVector(d));
    if (!isFinite(local) || lengthSquared(local) == 0) return {};
    const Vec2 st = gridCoordinates(local);
    return lookup(st.x, st.y);
}

float EnvMapEmitter::pdfEscaped(const Vec3& ref, const Vec3& d) const {
    (void)ref;
    if (bands_.empty()) return 0.0f;
    const Vec3 local = normalize(toLocal_.applyVector(d));
    if (!isFinite(local) || lengthSquared(local) == 0) return 0.0f;
    const Vec2 st = gridCoordinates(local);
    const size_t col = size_t(clampValue(int(st.x), 0, image_.width() - 1));
    const size_t row = size_t(clampValue(int(st.y), 0, image_.height() - 2));
    return cellPdf(row, col);
}

std::optional<EmitterSample> EnvMapEmitter::sample(const Vec3& ref, Vec2 u) const {
    if (bands_.empty()) return std::nullopt;
    float uBand = u.y, uCell = u.x;
    const size_t row = bands_.sampleReuse(uBand);
    const size_t col = cells_[row].sampleReuse(uCell);
    const float pdf = cellPdf(row, col);
    if (!(pdf > 0)) return std::nullopt;

    // Uniform in solid angle inside the cell: linear in cos(theta) and in phi. Double
    // precision keeps the point inside its cell for wide maps (col + u in float would
    // round onto the next cell's boundary).
    const double cosTheta =
        double(rowCos_[row]) + double(uBand) * (double(rowCos_[row + 1]) - rowCos_[row]);
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
    const double s = double(col) + uCell;
    const double phi = 2.0 * kPiD * (s + 0.5) / image_.width();
    const Vec3 local(float(std::sin(phi) * sinTheta), float(cosTheta),
                     float(-std::cos(phi) * sinTheta));
    const double t = std::acos(std::clamp(cosTheta, -1.0, 1.0)) / kPiD * (image_.height() - 1);

    EmitterSample es;
    es.wi = normalize(toWorld_.applyVector(local));
    es.dist = kInfinity;
    es.p = pointBeyondScene(ref, es.wi, sceneCenter_, sceneRadius_);
    es.radiance = lookup(float(s), clampValue(float(t), float(row), float(row + 1)));
    es.pdf = pdf;
    return es;
}

float EnvMapEmitter::power() const { return meanRadiance_ * kPi * 4.0f * kPi * sqr(sceneRadius_); }

}  // namespace ears
