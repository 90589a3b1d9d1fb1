// Builds media, phase functions and volume data from scene-file properties (Mitsuba
// 0.5/0.6 camelCase and 3.x snake_case names), beside the other factories of src/scene:
// media/ itself knows nothing of scene files. Parameters are listed in docs/media.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene/properties.h"

namespace ears {

std::shared_ptr<const Medium> createMedium(const Properties& props);
std::shared_ptr<const PhaseFunction> createPhase(const Properties& props);
std::shared_ptr<const VolumeGrid> createVolume(const Properties& props);

const std::vector<std::string>& knownMediumTypes();
const std::vector<std::string>& knownPhaseTypes();
const std::vector<std::string>& knownVolumeTypes();

}  // namespace ears
