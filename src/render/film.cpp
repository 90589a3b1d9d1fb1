#include "render/film.h"

namespace ears {

Film::Film(int width, int height, bool auxiliary, bool variance)
    : width_(width), height_(height), auxiliary_(auxiliary) {
    const size_t n = size_t(width) * size_t(height);
    sum_.assign(3 * n, 0.0);
    if (variance) sumSq_.assign(3 * n, 0.0);
    count_.assign(n, 0);
    if (auxiliary) {
        albedo_.assign(3 * n, 0.0f);
        normal_.assign(3 * n, 0.0f);
    }
}

void Film::addSample(int x, int y, const Rgb& L) {
    const size_t i = index(x, y);
    for (int c = 0; c < 3; ++c) sum_[3 * i + c] += L[c];
    if (!sumSq_.empty())
        for (int c = 0; c < 3; ++c) sumSq_[3 * i + c] += double(L[c]) * L[c];
    count_[i]++;
}

void Film::addAuxiliary(int x, int y, const Rgb& albedo, const Vec3& normal) {
    const size_t i = index(x, y);
    for (int c = 0; c < 3; ++c) {
        albedo_[3 * i + c] += albedo[c];
        normal_[3 * i + c] += normal[c];
    }
}

namespace {
constexpr size_t kFactorsPerPixel = DepthFactorSums::kKinds * DepthFactorSums::kDepths;
}

void Film::enableFactorMaps() {
    const size_t n = size_t(width_) * size_t(height_) * kFactorsPerPixel;
    factorSum_.assign(n, 0.0f);
    factorCount_.assign(n, 0.0f);
}

void Film::addFactors(int x, int y, const DepthFactorSums& f) {
    float* sum = &factorSum_[index(x, y) * kFactorsPerPixel];
    float* count = &factorCount_[index(x, y) * kFactorsPerPixel];
    for (int k = 0; k < DepthFactorSums::kKinds; ++k)
        for (int d = 0; d < DepthFactorSums::kDepths; ++d) {
            *sum++ += f.sum[k][d];
            *count++ += f.count[k][d];
        }
}

Image Film::factorMap(VertexKind kind, int depth) const {
    Image img(width_, height_);
    for (auto& p : img.pixels()) p = Rgb(1.0f);
    if (factorSum_.empty() || depth < 1 || depth > DepthFactorSums::kDepths) return img;
    const size_t offset = size_t(kind) * DepthFactorSums::kDepths + size_t(depth - 1);
    for (size_t i = 0; i < count_.size(); ++i) {
        const size_t k = i * kFactorsPerPixel + offset;
        if (factorCount_[k] > 0) img.pixels()[i] = Rgb(factorSum_[k] / factorCount_[k]);
    }
    return img;
}

Image Film::mean() const {
    Image img(width_, height_);
    for (size_t i = 0; i < count_.size(); ++i) {
        if (count_[i] == 0) continue;
        const double inv = 1.0 / double(count_[i]);
        img.pixels()[i] = Rgb(float(sum_[3 * i] * inv), float(sum_[3 * i + 1] * inv),
                              float(sum_[3 * i + 2] * inv));
    }
    return img;
}

Image Film::sampleVariance() const {
    Image img(width_, height_);
    if (sumSq_.empty()) return img;
    for (size_t i = 0; i < count_.size(); ++i) {
        const double n = double(count_[i]);
        if (n < 2) continue;
        Rgb v;
        for (int c = 0; c < 3; ++c) {
            const double m = sum_[3 * i + c] / n;
            v[c] = float(std::max(0.0, (sumSq_[3 * i + c] - n * m * m) / (n - 1)));
        }
        img.pixels()[i] = v;
    }
    return img;
}

Image Film::albedo() const {
    Image img(width_, height_);
    if (!auxiliary_) return img;
    for (size_t i = 0; i < count_.size(); ++i) {
        if (count_[i] == 0) continue;
        const float inv = 1.0f / float(count_[i]);
        img.pixels()[i] = Rgb(albedo_[3 * i], albedo_[3 * i + 1], albedo_[3 * i + 2]) * inv;
    }
    return img;
}

Image Film::normal() const {
    Image img(width_, height_);
    if (!auxiliary_) return img;
    for (size_t i = 0; i < count_.size(); ++i) {
        if (count_[i] == 0) continue;
        const float inv = 1.0f / float(count_[i]);
        img.pixels()[i] = Rgb(normal_[3 * i], normal_[3 * i + 1], normal_[3 * i + 2]) * inv;
    }
    return img;
}

void Film::sumOver(const ProcessGroup& group) {
    if (!group.distributed()) return;
    // One buffer of doubles: the counts are exact in a double up to 2^53 samples per pixel,
    // and float sums (albedo, normal, factors) widen without loss.
    std::vector<double> all;
    all.reserve(sum_.size() + sumSq_.size() + count_.size() + albedo_.size() + normal_.size() +
                factorSum_.size() + factorCount_.size());
    all.insert(all.end(), sum_.begin(), sum_.end());
    all.insert(all.end(), sumSq_.begin(), sumSq_.end());
    for (uint64_t c : count_) all.push_back(double(c));
    for (const auto* floats : {&albedo_, &normal_, &factorSum_, &factorCount_})
        all.insert(all.end(), floats->begin(), floats->end());
    group.sum(all);
    size_t at = 0;
    for (auto* doubles : {&sum_, &sumSq_})
        for (double& v : *doubles) v = all[at++];
    for (uint64_t& c : count_) c = uint64_t(all[at++]);
    for (auto* floats : {&albedo_, &normal_, &factorSum_, &factorCount_})
        for (float& v : *floats) v = float(all[at++]);
}

}  // namespace ears
