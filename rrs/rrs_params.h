// Parameters shared by every RRS policy (the scene's `rrsStrategy` integrator settings and
// the CLI's --rrs options map onto these).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/vec.h"

namespace ears {

// How a splitting factor accounts for the stochastic rounding of q to an integer number n
// of continuations (rrs/stochastic_rounding.h). Rounding makes n random, and the estimate
// (1 / q) sum_{i <= n} Lr_i then has variance Var[Lr] / q + f (1 - f) E[Lr]^2 / q^2 with
// f = q - floor(q): the paper's splitting model keeps only the first term (exact for integer
// q), although for q < 1 the same formula is its roulette model (f = q).
//   Ignored: the paper's factor, qS whenever it exceeds 1 (--split-rounding ignore).
//   Modelled: the q >= 1 that minimises the whole local objective (roundingAwareSplit in
//   rrs/fixed_point.h).
enum class SplitRounding { Ignored, Modelled };

struct RrsParams {
    // Start depth of classic RR, both for the `classic` method and for the classic RR that
    // the learning methods use while pre-training (Mitsuba's rrDepth; the paper uses 5).
    int rrDepth = 5;
    float classicMaxSurvival = 0.95f;
    // First depth at which the learning methods decide. The authors': EARS 1, ADRRS 2. EARS
    // starts at 2 here too (--ears-start-depth 1 restores the authors'): docs/performance.md
    // ("Where EARS starts") measures depth 2 as efficient or more on every scene tried, and
    // docs/rrs.md ("Where.") argues why.
    int earsStartDepth = 2;
    int adrrsStartDepth = 2;
    // Clamp of every learned factor (paper Sec. 5.1).
    float splittingMin = 0.05f;
    float splittingMax = 20.0f;
    // Camera samples with the largest squared relative error dropped per 1-spp pass.
    double outlierRejection = 10;  // per pass, on average (see ImageStatistics)
    // Iterations that use classic RR while the cache is being filled.
    int pretrainIterations = 3;

    // Statistics cache (rrs/statistics_cache.h).
    Bounds3 sceneBounds;         // invalid bounds -> unit cube
    Bounds3 mediaBounds;         // the medium vertices' root; invalid -> sceneBounds
    bool mediumVertices = true;  // false: no medium vertex can occur (CacheParams)
    size_t memoryCapBytes = size_t(24) << 20;
    uint64_t usableThreshold = 40000;
    uint64_t splitThreshold = 20000;
    // A surface bin below usableThreshold is used once it holds this many samples and its
    // family (it and its siblings) predicted their samples better than the coarser node
    // (CacheParams::earlyUseMinSamples); 0: off.
    uint64_t earlyUseMinSamples = 256;
    // EARS decides at a vertex only from a bin of at least this many samples; a thinner
    // bin (even the coarsest, which is used whatever its count) gives classic RR's factor,
    // as a bin with no samples does. A second moment from a few hundred heavy-tailed samples can be
    // off by a large factor, and the roulette it drives then adds variance, not efficiency
    // (issue 12, heavy tails). --ears-min-samples.
    uint64_t minDecisionSamples = 256;
    double cacheHistoryWeight = 1.0;  // see CacheParams::historyWeight
    // Medium nodes choose between their direction bins and all directions pooled by which
    // predicted their samples better (CacheParams::adaptiveMediumPooling;
    // --medium-bin-pooling adaptive|off). docs/performance.md measures it.
    bool adaptiveMediumPooling = true;
    // EARS-RRS' splitting variance: the pooled variance among the continuations of split
    // vertices (true, the default: docs/performance.md measures it 1.28x more efficient on
    // indirect-room and 1.5 % less on the EARS Cornell box) or the authors' bin variance
    // (false, --split-variance bin); see CacheParams::withinVertexVariance.
    bool withinVertexVariance = true;
    // Whether EARS-RRS' splitting factor accounts for the variance of rounding it to an
    // integer (SplitRounding above; --split-rounding). The paper's rule is the default:
    // modelling the rounding was no more efficient in equal-cost renders of three scenes
    // (docs/performance.md).
    SplitRounding splitRounding = SplitRounding::Ignored;
    // A constant multiplying EARS' image factor sqrt(C / V) in every decision
    // (--image-factor-scale), for sensitivity studies: 1 is the fixed point of the paper;
    // s multiplies both candidates of the fixed-point step, qS and qR (before the choice
    // between them and the clamp). The efficiency as a function of s tells whether EARS'
    // global trade of variance against cost is where the fixed point puts it
    // (docs/performance.md measures it).
    double imageFactorScale = 1.0;
};

}  // namespace ears
