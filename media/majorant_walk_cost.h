// What the free-flight walks through a grid medium cost with its majorants, measured
// before rendering by walking them: along random lines through the medium's bounds, one
// delta-tracking walk per line counts the majorant segments it visits and the null
// collisions it meets until its first real collision (where a path's walk would stop).
// HeterogeneousMedium compares the two for majorant cells of 4 and 8 voxels: finer cells
// bound thick media tighter (fewer null collisions), coarser cells cross thin media in
// fewer steps.
#pragma once

#include <cstdint>

namespace ears {

class HeterogeneousMedium;

struct MajorantWalkCost {
    double segments = 0;          // mean per line
    double nullCollisions = 0;    // mean per line
    uint64_t mostCollisions = 0;  // tentative collisions of the costliest line
    // In segment steps, a null collision counting `nullInSegments` of them.
    double steps(double nullInSegments) const { return segments + nullInSegments * nullCollisions; }
};

// Tentative collisions after which a line's walk is cut (and counted as that many).
inline constexpr uint64_t kMaxCollisionsPerLine = 4096;

// `lines` random lines (a uniform point of the bounds, a uniform direction, the whole
// chord), from the random sequence `seed`: the same medium gives the same estimate.
MajorantWalkCost estimateMajorantWalkCost(const HeterogeneousMedium& medium, int lines,
                                          uint64_t seed);

}  // namespace ears
