// The error of a rendered image against a reference, as the comparison tool measures it:
//   build/tests/bench/image_error render.exr reference.exr
// prints {"relmse": ..., "mse": ...} (relMSE with the 0.01 % worst pixels discarded, as
// `ears compare`). For benchmarks whose renders are not made by `ears compare`, such as
// the MPI runs of tests/bench/mpi_scaling.sh.
#include <iostream>

#include "core/image.h"
#include "render/image_metrics.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: image_error render.exr reference.exr" << std::endl;
        return 2;
    }
    try {
        const ears::Image image = ears::readImage(argv[1]);
        const ears::Image reference = ears::readImage(argv[2]);
        std::cout << "{\"relmse\": " << ears::relativeMse(image, reference)
                  << ", \"mse\": " << ears::meanSquaredError(image, reference) << "}" << std::endl;
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 2;
    }
}
