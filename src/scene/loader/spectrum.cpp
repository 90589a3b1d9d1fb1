#include "scene/loader/spectrum.h"

#include <array>
#include <cmath>

namespace ears {

namespace {

// One lobe of the fit: a Gaussian with different widths left and right of its peak.
double lobe(double x, double mu, double sigmaLeft, double sigmaRight) {
    const double t = (x - mu) / (x < mu ? sigmaLeft : sigmaRight);
    return std::exp(-0.5 * t * t);
}

double cmfX(double l) {
    return 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
           0.065 * lobe(l, 501.1, 20.4, 26.2);
}
double cmfY(double l) {
    return 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1);
}
double cmfZ(double l) {
    return 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8);
}

// The visible range Mitsuba integrates over, in 1 nm steps.
constexpr double kLambdaMin = 360.0;
constexpr double kLambdaMax = 830.0;
constexpr double kStep = 1.0;

std::array<double, 3> xyzToLinearSrgb(const std::array<double, 3>& xyz) {
    // IEC 61966-2-1 (D65) matrix.
    return {3.2404542 * xyz[0] - 1.5371385 * xyz[1] - 0.4985314 * xyz[2],
            -0.9692660 * xyz[0] + 1.8760108 * xyz[1] + 0.0415560 * xyz[2],
            0.0556434 * xyz[0] - 0.2040259 * xyz[1] + 1.0572252 * xyz[2]};
}

template <typename Spectrum>
std::array<double, 3> integrateRgb(const Spectrum& s) {
    std::array<double, 3> xyz{0, 0, 0};
    for (double l = kLambdaMin; l <= kLambdaMax + 1e-9; l += kStep) {
        // Trapezoid rule: the end points count half.
        const double w = (l == kLambdaMin || l + kStep > kLambdaMax + 1e-9) ? 0.5 : 1.0;
        const double v = s(l) * w;
        xyz[0] += v * cmfX(l);
        xyz[1] += v * cmfY(l);
        xyz[2] += v * cmfZ(l);
    }
    return xyzToLinearSrgb(xyz);
}

// RGB of the constant spectrum 1, computed once; dividing by it makes "1" white.
const std::array<double, 3>& whiteRgb() {
    static const std::array<double, 3> white = integrateRgb([](double) { return 1.0; });
    return white;
}

}  // namespace

float cieX(float lambdaNm) { return float(cmfX(lambdaNm)); }
float cieY(float lambdaNm) { return float(cmfY(lambdaNm)); }
float cieZ(float lambdaNm) { return float(cmfZ(lambdaNm)); }

Rgb sampledSpectrumToRgb(const std::vector<std::pair<float, float>>& samples) {
    if (samples.empty()) return Rgb(0.0f);
    if (samples.size() == 1) return Rgb(samples[0].second);
    const auto eval = [&samples](double l) -> double {
        if (l < samples.front().first || l > samples.back().first) return 0.0;
        for (size_t i = 1; i < samples.size(); ++i) {
            if (l <= samples[i].first) {
                const double l0 = samples[i - 1].first, l1 = samples[i].first;
                const double t = l1 > l0 ? (l - l0) / (l1 - l0) : 1.0;
                return (1 - t) * samples[i - 1].second + t * samples[i].second;
            }
        }
        return samples.back().second;
    };
    const std::array<double, 3> rgb = integrateRgb(eval);
    const std::array<double, 3>& white = whiteRgb();
    return {float(rgb[0] / white[0]), float(rgb[1] / white[1]), float(rgb[2] / white[2])};
}

}  // namespace ears
