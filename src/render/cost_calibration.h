// Measures the weights of the `work` cost model (render/cost_model.h) on this machine and
// scene: the time of one ray cast (Embree intersection and hit shading, over random rays
// through the scene's bounds) against the time of one density lookup and of one majorant
// segment in the scene's media (random points and rays within the media's bounds). A few
// tens of milliseconds at start-up; the median of several timed rounds resists the noise
// of a loaded machine.
#pragma once

#include "render/cost_model.h"

namespace ears {

class Scene;

struct CostCalibration {
    CostModel model;
    double raySeconds = 0, lookupSeconds = 0, segmentSeconds = 0;  // per operation
};

// For a scene without media the weights are 0 (nothing but rays to count).
CostCalibration calibrateWorkCost(const Scene& scene);

}  // namespace ears
