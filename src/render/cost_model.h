// The cost model of the RRS decisions: what a camera sample's splitting tree (and each
// vertex's subtree) costs, in units of one traced ray.
//
// As in the EARS authors' implementation every ray costs 1 (camera, shadow, continuation;
// render_stats.h charges them). In media much of the time is tracking instead: density
// lookups at tentative collisions and majorant segments walked, which rays do not count.
// The `work` model adds them with weights measured on this machine and this scene at start-up
// (render/cost_calibration.h), so that a vertex deep in a dense cloud is not priced like one
// on a wall. `time` is `work` plus the fixed cost of a camera sample (its random numbers,
// filter sample, camera set-up and film update), which only the image's mean cost C needs:
// it is timed while rendering (render/sample_overhead.h), and each iteration's value is in
// the render JSON. `--cost rays|work|time` selects the model; the render JSON records the
// weights.
#pragma once

#include <string>

#include "media/tracking.h"

namespace ears {

enum class CostMode { Rays, Work, Time };

struct CostModel {
    CostMode mode = CostMode::Rays;
    double perLookup = 0;   // one tentative collision (a density lookup), in rays
    double perSegment = 0;  // one majorant segment walked, in rays

    // The cost of `rays` traced rays and the tracking `work` done.
    double cost(double rays, const TrackingWork& work) const {
        return rays + perLookup * double(work.collisions) + perSegment * double(work.segments);
    }
};

// "rays", "work" or "time"; throws InputError naming them otherwise.
CostMode parseCostMode(const std::string& name);
const char* costModeName(CostMode mode);

}  // namespace ears
