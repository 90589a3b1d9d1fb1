// Plugin factories, keyed by the scene file's type string. Each throws InputError through
// Properties::fail for an unknown type, listing the known ones.
#pragma once

#include <string>
#include <vector>

#include "scene/bsdf.h"
#include "scene/emitter.h"
#include "scene/properties.h"
#include "scene/shape.h"
#include "scene/texture.h"

namespace ears {

BsdfRef createBsdf(const Properties& props);
TextureRef createTexture(const Properties& props);
EmitterRef createEmitter(const Properties& props);
ShapeRef createShape(const Properties& props);

const std::vector<std::string>& knownBsdfTypes();
const std::vector<std::string>& knownTextureTypes();
const std::vector<std::string>& knownEmitterTypes();
const std::vector<std::string>& knownShapeTypes();

}  // namespace ears
