// MPI_COMM_WORLD as a ProcessGroup (core/process_group.h), for `mpirun -np N ears ...`
// and Slurm's `srun`. Built only with -DEARS_MPI=ON.
#pragma once

#include <chrono>
#include <string>

#include "core/process_group.h"

namespace ears {

class MpiProcessGroup final : public ProcessGroup {
public:
    // MPI_Init_thread (only the main thread calls MPI); MPI_Finalize in the destructor.
    MpiProcessGroup(int* argc, char*** argv);
    ~MpiProcessGroup() override;
    MpiProcessGroup(const MpiProcessGroup&) = delete;
    MpiProcessGroup& operator=(const MpiProcessGroup&) = delete;

    // True when an MPI launcher (mpirun, mpiexec, srun with PMI/PMIx) started this process:
    // a plain `ears scene.xml` of an MPI build then never touches MPI.
    static bool launchedByMpi();
    // Processes of this job on this machine (Open MPI's local size; 1 if unknown).
    static int ranksOnThisNode();
    // The default render threads of this rank: the cores the launcher bound it to, when it
    // bound it to part of the machine (oneTBB's default follows the affinity mask; Slurm's
    // --cpus-per-task, Open MPI's --map-by ...:PE=n), else the machine's cores divided
    // among the ranks on it.
    static int defaultThreads();

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    void sum(std::span<double> values) const override;
    void maximum(std::span<double> values) const override;
    void broadcast(std::span<double> values) const override;
    std::vector<double> gather(std::span<const double> values) const override;
    CommunicationTotals communication() const override { return totals_; }

    // Ends the whole job from one rank (every rank's process exits with `code`): what a rank
    // that failed must do, so that the others do not wait for it forever.
    [[noreturn]] void abort(int code) const;

private:
    using Clock = std::chrono::steady_clock;
    // Counts one collective that started at `start` and sent `bytes` from this process.
    void record(uint64_t bytes, Clock::time_point start) const;

    int rank_ = 0, size_ = 1;
    mutable CommunicationTotals totals_;
};

}  // namespace ears
