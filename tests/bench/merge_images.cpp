// One reference from several independent renders of the same scene:
//   build/tests/bench/merge_images out.exr a.exr b.exr ...
// writes the average of the inputs weighted by their samples per pixel, read from each
// render's JSON beside it (a.json: "spp" -> "mean"), so that a reference can grow by
// adding renders of further seeds instead of being rendered again from scratch. Each input
// is an unbiased estimate of the same image and the weights do not depend on the images,
// so the merge is unbiased; weighting by spp is what one render of the summed samples would
// do. The renders must have independent seeds (the tool cannot tell).
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"

namespace {

double samplesPerPixel(const std::string& exrPath) {
    const std::string stem = exrPath.size() > 4 && exrPath.ends_with(".exr")
                                 ? exrPath.substr(0, exrPath.size() - 4)
                                 : exrPath;
    const std::string jsonPath = stem + ".json";
    std::ifstream in(jsonPath);
    if (!in) throw std::runtime_error(jsonPath + ": cannot open the render's JSON");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("spp") || !j["spp"].contains("mean") ||
        !j["spp"]["mean"].is_number())
        throw std::runtime_error(jsonPath +
                                 ": expected a render JSON with \"spp\": {\"mean\": ...}");
    const double spp = j["spp"]["mean"].get<double>();
    if (!(spp > 0)) throw std::runtime_error(jsonPath + ": spp must be positive");
    return spp;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: merge_images out.exr a.exr [b.exr ...]" << std::endl;
        return 2;
    }
    try {
        ears::Image sum;
        double totalSpp = 0;
        for (int i = 2; i < argc; ++i) {
            const ears::Image image = ears::readImage(argv[i]);
            const double spp = samplesPerPixel(argv[i]);
            if (sum.empty()) {
                sum = ears::Image(image.width(), image.height());
            } else if (image.width() != sum.width() || image.height() != sum.height()) {
                throw std::runtime_error(std::string(argv[i]) + ": expected " +
                                         std::to_string(sum.width()) + "x" +
                                         std::to_string(sum.height()) + " pixels like " + argv[2]);
            }
            for (size_t p = 0; p < sum.pixels().size(); ++p)
                sum.pixels()[p] += image.pixels()[p] * float(spp);
            totalSpp += spp;
            std::cout << argv[i] << ": " << spp << " spp" << std::endl;
        }
        for (ears::Rgb& p : sum.pixels()) p = p * float(1.0 / totalSpp);
        ears::writeExr(argv[1], sum);
        std::cout << "wrote " << argv[1] << ": " << totalSpp << " spp" << std::endl;
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 2;
    }
}
