// Filter importance sampling end to end: a camera looks at an emitter whose straight edge
// runs through the optical axis, so a pixel at film column x sees light exactly where
// its sample's film position lies on the lit side of the centre line. The expected value
// of each pixel is then the filter's CDF across the edge (computed here by quadrature of
// the filter, independently of the sampler), tested per pixel against its own variance.
// The box filter gives a hard step; Gaussian a smooth ramp; Mitchell and Lanczos ring
// (values below 0 and above 1 next to the edge).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/render_test_util.h"
#include "scene/pixel_filter.h"

namespace ears {
namespace {

std::string edgeScene(const std::string& rfilter) {
    return R"(<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="20"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/>)" +
           rfilter + R"(</film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale x="5" y="10"/><translate x="5"/></transform>
    <emitter type="area"><rgb name="radiance" value="1"/></emitter>
  </shape>
</scene>)";
}

// Probability that centre + offset lies beyond `edge` (offset drawn from the filter, each
// sample weighted): the integral of f over (edge - centre, r], normalised.
double beyondEdge(const PixelFilter& f, double distance) {
    const int n = 100000;
    const double r = f.radius(), h = 2 * r / n;
    double all = 0, beyond = 0;
    for (int i = 0; i < n; ++i) {
        const double x = -r + (i + 0.5) * h;
        all += f.eval(x);
        if (x > distance) beyond += f.eval(x);
    }
    return beyond / all;
}

void expectEdgeProfile(const std::string& rfilter, const FilterSettings& settings) {
    SCOPED_TRACE(settings.type);
    const auto scene = test::sceneFromXml(edgeScene(rfilter));
    ASSERT_EQ(scene->film.filter.type, settings.type);
    const SessionResult r = test::renderScene(*scene, 512, "classic", 5);
    const Film& film = *r.film;
    const Image mean = film.mean(), var = film.sampleVariance();
    const PixelFilter f(settings);
    const int w = film.width();
    const double centreLine = w / 2.0;
    // Which side is lit depends on the camera's handedness: read it off the far columns.
    const bool litRight = mean.at(w - 1, 0).r > mean.at(0, 0).r;
    // Columns pool their rows (all rows see the same profile): a column of a few thousand
    // samples resolves the filter's tails, which a single pixel sees only a few times.
    const double level = test::sidakLevel(1e-3, double(w));
    int failures = 0;
    for (int x = 0; x < w; ++x) {
        const double centre = x + 0.5;
        const double expected =
            litRight ? beyondEdge(f, centreLine - centre) : 1 - beyondEdge(f, centreLine - centre);
        double sum = 0, varianceOfMean = 0;
        for (int y = 0; y < film.height(); ++y) {
            sum += mean.at(x, y).r;
            varianceOfMean += double(var.at(x, y).r) / double(film.sampleCount(x, y));
        }
        const double rows = film.height();
        const double columnMean = sum / rows, se = std::sqrt(varianceOfMean) / rows;
        if (expected == 0) {
            // Farther from the edge than the filter reaches: exactly black.
            EXPECT_EQ(columnMean, 0.0) << "column " << x;
            continue;
        }
        const double p = test::twoSidedNormalP((columnMean - expected) / std::max(se, 1e-7));
        if (p < level && failures++ < 5)
            ADD_FAILURE() << "column " << x << ": " << columnMean << " expected " << expected
                          << " +- " << se;
    }
    EXPECT_EQ(failures, 0);
}

TEST(FilterRender, EdgeProfilesAreTheFilterCdf) {
    FilterSettings box;
    expectEdgeProfile(R"(<rfilter type="box"/>)", box);
    FilterSettings gaussian;
    gaussian.type = "gaussian";
    expectEdgeProfile("", gaussian);  // Mitsuba's default filter
    FilterSettings mitchell;
    mitchell.type = "mitchell";
    expectEdgeProfile(R"(<rfilter type="mitchell"/>)", mitchell);
    FilterSettings lanczos;
    lanczos.type = "lanczos";
    lanczos.lobes = 2;
    expectEdgeProfile(R"(<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>)",
                      lanczos);
}

}  // namespace
}  // namespace ears
