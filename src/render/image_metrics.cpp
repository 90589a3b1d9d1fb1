#include "render/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ears {

double relativeMse(const Image& image, const Image& reference, double discardFraction,
                   double epsilon) {
    if (image.width() != reference.width() || image.height() != reference.height())
        throw std::invalid_argument("image is " + std::to_string(image.width()) + "x" +
                                    std::to_string(image.height()) + ", reference is " +
                                    std::to_string(reference.width()) + "x" +
                                    std::to_string(reference.height()));
    const size_t n = image.pixels().size();
    std::vector<double> errors(n);
    for (size_t i = 0; i < n; ++i) {
        const Rgb& a = image.pixels()[i];
        const Rgb& r = reference.pixels()[i];
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = double(a[c]) - r[c];
            e += d * d / (double(r[c]) * r[c] + epsilon);
        }
        errors[i] = std::isfinite(e) ? e / 3.0 : 1e30;  // a NaN pixel is the worst pixel
    }
    const size_t keep = n - std::min(n, size_t(std::floor(double(n) * discardFraction)));
    if (keep == 0) return 0;
    std::nth_element(errors.begin(), errors.begin() + ptrdiff_t(keep - 1), errors.end());
    double sum = 0;
    for (size_t i = 0; i < keep; ++i) sum += errors[i];
    return sum / double(keep);
}

Image relativeErrorImage(const Image& image, const Image& reference, double epsilon) {
    if (image.width() != reference.width() || image.height() != reference.height())
        throw std::invalid_argument("image is " + std::to_string(image.width()) + "x" +
                                    std::to_string(image.height()) + ", reference is " +
                                    std::to_string(reference.width()) + "x" +
                                    std::to_string(reference.height()));
    Image out(image.width(), image.height());
    for (size_t i = 0; i < image.pixels().size(); ++i) {
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = double(image.pixels()[i][c]) - double(reference.pixels()[i][c]);
            e += d * d / (double(reference.pixels()[i][c]) * reference.pixels()[i][c] + epsilon);
        }
        out.pixels()[i] = Rgb(float(std::isfinite(e) ? e / 3.0 : 1e30));
    }
    return out;
}

double meanSquaredError(const Image& image, const Image& reference) {
    if (image.width() != reference.width() || image.height() != reference.height())
        throw std::invalid_argument("image is " + std::to_string(image.width()) + "x" +
                                    std::to_string(image.height()) + ", reference is " +
                                    std::to_string(reference.width()) + "x" +
                                    std::to_string(reference.height()));
    const size_t n = image.pixels().size();
    if (n == 0) return 0;
    double sum = 0;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = double(image.pixels()[i][c]) - double(reference.pixels()[i][c]);
            sum += d * d;
        }
    return sum / double(3 * n);
}

}  // namespace ears
