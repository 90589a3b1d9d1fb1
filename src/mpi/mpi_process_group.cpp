#include "mpi/mpi_process_group.h"

#include <mpi.h>
#include <tbb/info.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace ears {

namespace {

void check(int status, const char* what) {
    if (status == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(status, text, &length);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, size_t(length)));
}

// MPI counts are int, and messages beyond 2 GiB have tripped MPI implementations: long
// buffers go in pieces of 1 GiB (2^27 doubles).
constexpr size_t kMaxCount = size_t(1) << 27;

template <class F>
void inPieces(std::span<double> values, F&& f) {
    for (size_t offset = 0; offset < values.size(); offset += kMaxCount)
        f(values.data() + offset, int(std::min(kMaxCount, values.size() - offset)));
}

}  // namespace

MpiProcessGroup::MpiProcessGroup(int* argc, char*** argv) {
    int provided = 0;
    check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    // Errors come back as codes (turned into exceptions above) rather than aborting inside MPI.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiProcessGroup::~MpiProcessGroup() { MPI_Finalize(); }

bool MpiProcessGroup::launchedByMpi() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE",
                             "MPI_LOCALNRANKS", "MV2_COMM_WORLD_SIZE"})
        if (std::getenv(name)) return true;
    return false;
}

int MpiProcessGroup::ranksOnThisNode() {
    for (const char* name :
         {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"})
        if (const char* v = std::getenv(name)) {
            const int n = std::atoi(v);
            if (n > 0) return n;
        }
    return 1;
}

int MpiProcessGroup::defaultThreads() {
    const int allowed = int(tbb::info::default_concurrency());
    const int machine = int(std::thread::hardware_concurrency());
    if (machine > 0 && allowed < machine) return std::max(1, allowed);  // bound by the launcher
    return std::max(1, allowed / ranksOnThisNode());
}

namespace {

void allReduce(std::span<double> values, MPI_Op op) {
    inPieces(values, [op](double* data, int count) {
        check(MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_DOUBLE, op, MPI_COMM_WORLD),
              "MPI_Allreduce");
    });
}

}  // namespace

void MpiProcessGroup::record(uint64_t bytes, Clock::time_point start) const {
    totals_.bytes += bytes;
    totals_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    ++totals_.calls;
}

void MpiProcessGroup::sum(std::span<double> values) const {
    const auto start = Clock::now();
    allReduce(values, MPI_SUM);
    record(values.size_bytes(), start);
}

void MpiProcessGroup::maximum(std::span<double> values) const {
    const auto start = Clock::now();
    allReduce(values, MPI_MAX);
    record(values.size_bytes(), start);
}

void MpiProcessGroup::broadcast(std::span<double> values) const {
    const auto start = Clock::now();
    inPieces(values, [](double* data, int count) {
        check(MPI_Bcast(data, count, MPI_DOUBLE, 0, MPI_COMM_WORLD), "MPI_Bcast");
    });
    record(rank_ == 0 ? values.size_bytes() : 0, start);
}

std::vector<double> MpiProcessGroup::gather(std::span<const double> values) const {
    if (values.size() > size_t(INT_MAX)) throw std::length_error("MPI gather of too many values");
    const auto start = Clock::now();
    std::vector<double> all(values.size() * size_t(size_));
    check(MPI_Allgather(values.data(), int(values.size()), MPI_DOUBLE, all.data(),
                        int(values.size()), MPI_DOUBLE, MPI_COMM_WORLD),
          "MPI_Allgather");
    record(values.size_bytes(), start);
    return all;
}

void MpiProcessGroup::abort(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; this keeps [[noreturn]] honest
}

}  // namespace ears
