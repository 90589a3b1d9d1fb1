// The processes that render one image together: MPI ranks (src/mpi/), or this process
// alone. The render loop, the learning loop, the film and the EARS statistics cache see
// only this interface, so the default build has no MPI in it and a single process pays
// nothing: its sums and broadcasts are identities.
//
// Every operation is collective: all processes of the group must call it, in the same
// order and with the same lengths, from the thread that created the group.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace ears {

// What a group has exchanged so far (for the per-iteration communication figures).
struct CommunicationTotals {
    uint64_t bytes = 0;  // payload sent by this process
    double seconds = 0;  // wall time spent in collectives, waiting included
    uint64_t calls = 0;
};

class ProcessGroup {
public:
    virtual ~ProcessGroup() = default;

    virtual int rank() const = 0;
    virtual int size() const = 0;
    bool isRoot() const { return rank() == 0; }
    bool distributed() const { return size() > 1; }

    // Element-wise sum over all processes, in place; every process gets the same result.
    virtual void sum(std::span<double> values) const = 0;
    // Element-wise maximum, in place, on every process.
    virtual void maximum(std::span<double> values) const = 0;
    // Rank 0's values, on every process.
    virtual void broadcast(std::span<double> values) const = 0;
    // Every process's `values` (the same length everywhere) in rank order, on every process.
    virtual std::vector<double> gather(std::span<const double> values) const = 0;

    virtual CommunicationTotals communication() const { return {}; }
};

// This process alone.
class SingleProcess final : public ProcessGroup {
public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    void sum(std::span<double>) const override {}
    void maximum(std::span<double>) const override {}
    void broadcast(std::span<double>) const override {}
    std::vector<double> gather(std::span<const double> values) const override {
        return {values.begin(), values.end()};
    }
};

// The group of a render that was given none.
inline const ProcessGroup& singleProcess() {
    static const SingleProcess group;
    return group;
}

}  // namespace ears
