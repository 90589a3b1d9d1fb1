#include "render/distributed_render.h"

#include <vector>

namespace ears {

namespace {

// The additive counters of a kind, in a fixed order.
void appendKind(std::vector<double>& out, const VertexKindCounters& k) {
    out.insert(out.end(), {double(k.vertices), k.factorSum, double(k.split),
                           double(k.extraBranches), double(k.killed), k.costSum});
    for (uint64_t v : k.depthVertices) out.push_back(double(v));
    for (double v : k.depthFactorSum) out.push_back(v);
}

void readKind(const std::vector<double>& in, size_t& at, VertexKindCounters& k) {
    k.vertices = uint64_t(in[at++]);
    k.factorSum = in[at++];
    k.split = uint64_t(in[at++]);
    k.extraBranches = uint64_t(in[at++]);
    k.killed = uint64_t(in[at++]);
    k.costSum = in[at++];
    for (uint64_t& v : k.depthVertices) v = uint64_t(in[at++]);
    for (double& v : k.depthFactorSum) v = in[at++];
}

}  // namespace

RenderRun pooledRun(const RenderRun& local, const ProcessGroup& group) {
    if (!group.distributed()) return local;
    const RenderCounters& c = local.counters;
    // Counts travel as doubles: exact up to 2^53, far beyond any render's.
    std::vector<double> sums = {double(c.cameraSamples),    double(c.cameraRays),
                                double(c.shadowRays),       double(c.continuationRays),
                                double(c.depthCapHits),     double(c.nonFiniteSamples),
                                double(c.realScatterEvents), double(c.nullCollisions),
                                double(c.majorantSteps),    double(c.workBoundHits),
                                local.costSum,              double(local.passes)};
    for (const VertexKindCounters& k : c.kinds) appendKind(sums, k);
    group.sum(sums);
    double maxima[] = {c.maxSampleCost, local.seconds, local.interrupted ? 1.0 : 0.0};
    group.maximum(maxima);

    RenderRun out;
    RenderCounters& o = out.counters;
    size_t at = 0;
    for (uint64_t* v : {&o.cameraSamples, &o.cameraRays, &o.shadowRays, &o.continuationRays,
                        &o.depthCapHits, &o.nonFiniteSamples, &o.realScatterEvents,
                        &o.nullCollisions, &o.majorantSteps, &o.workBoundHits})
        *v = uint64_t(sums[at++]);
    out.costSum = sums[at++];
    out.passes = int(sums[at++]);
    for (VertexKindCounters& k : o.kinds) readKind(sums, at, k);
    o.maxSampleCost = maxima[0];
    out.seconds = maxima[1];
    out.interrupted = maxima[2] > 0;
    return out;
}

nlohmann::json processStatistics(const RenderRun& local, int threads, const ProcessGroup& group) {
    const double mine[] = {double(local.counters.totalRays()), local.seconds, double(local.passes),
                           double(threads)};
    const std::vector<double> all = group.gather(mine);
    nlohmann::json ranks = nlohmann::json::array();
    for (int r = 0; r < group.size(); ++r) {
        const double* v = &all[size_t(r) * 4];
        ranks.push_back({{"rank", r},
                         {"rays", v[0]},
                         {"seconds", v[1]},
                         {"passes", v[2]},
                         {"threads", v[3]},
                         {"rays_per_second", v[1] > 0 ? v[0] / v[1] : 0.0}});
    }
    const CommunicationTotals comm = group.communication();
    return {{"ranks", group.size()},
            {"threads_per_rank", threads},
            {"per_rank", ranks},
            {"communication", {{"bytes_sent", comm.bytes},
                               {"seconds", comm.seconds},
                               {"collectives", comm.calls}}}};
}

}  // namespace ears
