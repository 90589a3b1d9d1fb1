// Mitsuba's `envmap`: an HDR latitude-longitude image at infinity, importance sampled.
//
// Convention (Mitsuba 3's envmap.cpp, which the validation references were rendered
// with). In the emitter's local frame (+y up) a direction with polar angle theta from +y
// and azimuth phi is
//     d = (sin(phi) sin(theta), cos(theta), -cos(phi) sin(theta)),
//     u = phi / 2pi = atan2(d.x, -d.z) / 2pi (wrapped to [0,1)),  v = theta / pi.
// The image's texels are the vertices of a bilinear grid: pixel (x, y) of a W x H image
// sits at u = (x + 0.5) / W and v = y / (H - 1), so the first row is the +y pole, the last
// row the -y pole, and the grid wraps around in u (between column W-1 and column 0).
// Radiance is the bilinear interpolation of that grid, exactly as Mitsuba 3 evaluates it.
// (Mitsuba 0.5 uses the same direction -> (u, v) formula but puts texel centres at
// v = (y + 0.5) / H; we follow Mitsuba 3 for both dialects.)
//
// Sampling: one cell per grid quad (W x (H-1) cells). A cell is picked with probability
// proportional to the mean luminance of its four corners times its solid angle, i.e. the
// map's luminance x sin(theta) integrated over the cell; inside the cell the direction is
// uniform in solid angle (uniform in phi and in cos(theta)). The density is therefore
// piecewise constant in solid angle and finite at the poles; it is built from the same
// grid as the bilinear radiance, so every direction with nonzero radiance has pdf > 0.
#pragma once

#include <vector>

#include "core/distribution.h"
#include "core/image.h"
#include "core/transform.h"
#include "scene/emitter.h"

namespace ears {

class EnvMapEmitter final : public Emitter {
public:
    // Throws InputError when the image is smaller than 1 x 2 pixels.
    EnvMapEmitter(Image image, float scale, const Transform& toWorld);

    void preprocess(const Vec3& sceneCenter, float sceneRadius) override;
    std::optional<EmitterSample> sample(const Vec3& ref, Vec2 u) const override;
    Rgb radianceEscaped(const Vec3& d) const override;
    float pdfEscaped(const Vec3& ref, const Vec3& d) const override;
    bool isInfinite() const override { return true; }
    // Flux entering the scene's bounding sphere: mean radiance * pi * (4 pi r^2).
    float power() const override;

    int width() const { return image_.width(); }
    int height() const { return image_.height(); }

private:
    // Bilinear lookup at grid coordinates s in [0, W) (wrapping), t in [0, H-1].
    Rgb lookup(float s, float t) const;
    // Local unit direction -> grid coordinates.
    Vec2 gridCoordinates(const Vec3& local) const;
    float cellPdf(size_t row, size_t col) const;

    Image image_;  // already multiplied by `scale`
    Transform toWorld_, toLocal_;
    std::vector<float> rowCos_;          // cos(theta) of each grid row, H entries
    std::vector<float> rowSolidAngle_;   // solid angle of one cell of each band, H-1 entries
    Distribution1D bands_;               // picks a band of cells (marginal)
    std::vector<Distribution1D> cells_;  // picks a cell within a band (conditional)
    float meanRadiance_ = 0;             // solid-angle mean of the channel average
    Vec3 sceneCenter_{0.0f};
    float sceneRadius_ = 1.0f;
};

}  // namespace ears
