#include "render/distributed_render.h"

#include <chrono>
#include <vector>

#include "render/film.h"

namespace ears {

namespace {

// The additive counters of a kind, in a fixed order.
void appendKind(std::vector<double>& out, const VertexKindCounters& k) {
    out.insert(out.end(),
               {double(k.vertices), k.factorSum, double(k.split), double(k.extraBranches),
                double(k.killed), k.costSum, k.ownCostSum, double(k.lightSamplesRouletted)});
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
    k.ownCostSum = in[at++];
    k.lightSamplesRouletted = uint64_t(in[at++]);
    for (uint64_t& v : k.depthVertices) v = uint64_t(in[at++]);
    for (double& v : k.depthFactorSum) v = in[at++];
}

}  // namespace

RenderRun renderPassRounds(const Scene& scene, const Integrator& integrator, Film& film,
                           const RenderBudget& budget, PassOptions options,
                           const std::atomic<bool>* cancel, const ProgressCallback& progress,
                           const CheckpointRequest& checkpoints, const ProcessGroup& group) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto elapsed = [&] {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    const int size = group.size(), share = passShare(budget.spp, group.rank(), size);
    const uint64_t first = options.firstSampleIndex;
    CheckpointSchedule schedule(checkpoints);
    size_t nextTime = 0;  // the first checkpoint time not yet used as a round's end
    RenderRun total;
    int done = 0;  // this process's passes so far
    for (;;) {
        // Rank 0 plans the round: it ends at the next checkpoint within the budget, or is
        // the last one.
        double plan[] = {0.0, 1.0};  // end of the round (seconds), is it the last
        if (group.isRoot()) {
            while (nextTime < checkpoints.seconds.size() &&
                   checkpoints.seconds[nextTime] <= elapsed())
                ++nextTime;
            if (nextTime < checkpoints.seconds.size() &&
                (budget.seconds <= 0 || checkpoints.seconds[nextTime] < budget.seconds)) {
                plan[0] = checkpoints.seconds[nextTime];
                plan[1] = 0.0;
            }
        }
        group.broadcast(plan);
        const bool last = plan[1] > 0;
        RenderBudget round;
        // A round before the last ends between passes, so that no pass is cut and the next
        // round's samples follow on; the last stops as a one-process render does.
        round.wholePasses = last ? budget.wholePasses : true;
        round.seconds = last ? (budget.seconds > 0 ? std::max(1e-9, budget.seconds - elapsed()) : 0)
                             : std::max(1e-9, plan[0] - elapsed());
        round.spp = budget.spp > 0 ? share - done : 0;
        RenderRun run;
        if (!(budget.spp > 0 && round.spp <= 0)) {
            // This process's k-th pass has sample number k * size + rank, whatever the rounds.
            options.firstSampleIndex = first + uint64_t(done) * options.sampleStride;
            ProgressCallback overall;
            if (progress)
                overall = [&](const PassProgress& p) {
                    PassProgress g = p;
                    g.passesDone = done + p.passesDone;
                    g.passesPlanned = share;
                    g.seconds = elapsed();
                    g.budgetSeconds = budget.seconds;
                    progress(g);
                };
            run = renderPasses(scene, integrator, film, round, options, cancel, overall);
        }
        done += run.passes;
        total.counters += run.counters;
        total.costSum += run.costSum;
        total.passes += run.passes;
        total.interrupted = total.interrupted || run.interrupted;
        total.seconds = elapsed();
        // The end of a round: did any process stop, has any work left, and the checkpoints
        // due on rank 0's clock, taken from the pooled film.
        // (a process with no passes left still answers a cancel)
        if (cancel && cancel->load()) total.interrupted = true;
        double state[] = {total.interrupted ? 1.0 : 0.0,
                          budget.spp > 0 && done < share ? 1.0 : 0.0};
        group.maximum(state);
        double now[] = {elapsed()};
        group.broadcast(now);
        const std::vector<double> due = schedule.due(now[0]);
        if (!due.empty()) {
            Film pooled = film;
            pooled.sumOver(group);
            double passes[] = {double(done)};
            group.sum(passes);
            const Image image = pooled.mean();
            for (double target : due)
                checkpoints.callback(Checkpoint{target, now[0], int(passes[0]), image});
        }
        const bool interrupted = state[0] > 0, workLeft = state[1] > 0;
        if (interrupted) total.interrupted = true;
        if (last || interrupted || (budget.spp > 0 && !workLeft)) break;
    }
    return total;
}

RenderRun pooledRun(const RenderRun& local, const ProcessGroup& group) {
    if (!group.distributed()) return local;
    const RenderCounters& c = local.counters;
    // Counts travel as doubles: exact up to 2^53, far beyond any render's.
    std::vector<double> sums = {double(c.cameraSamples),
                                double(c.cameraRays),
                                double(c.shadowRays),
                                double(c.continuationRays),
                                double(c.depthCapHits),
                                double(c.nonFiniteSamples),
                                double(c.realScatterEvents),
                                double(c.nullCollisions),
                                double(c.majorantSteps),
                                double(c.shadowLookups),
                                double(c.workBoundHits),
                                double(c.sceneQueriesSkipped),
                                local.costSum,
                                double(local.passes)};
    for (const VertexKindCounters& k : c.kinds) appendKind(sums, k);
    group.sum(sums);
    double maxima[] = {c.maxSampleCost, local.seconds, local.interrupted ? 1.0 : 0.0};
    group.maximum(maxima);

    RenderRun out;
    RenderCounters& o = out.counters;
    size_t at = 0;
    for (uint64_t* v :
         {&o.cameraSamples, &o.cameraRays, &o.shadowRays, &o.continuationRays, &o.depthCapHits,
          &o.nonFiniteSamples, &o.realScatterEvents, &o.nullCollisions, &o.majorantSteps,
          &o.shadowLookups, &o.workBoundHits, &o.sceneQueriesSkipped})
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
            {"communication",
             {{"bytes_sent", comm.bytes}, {"seconds", comm.seconds}, {"collectives", comm.calls}}}};
}

}  // namespace ears
