// Readers for the scene-file elements that become render settings rather than objects:
// the sensor, its film, reconstruction filter and sampler, and the integrator.
#pragma once

#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/properties.h"
#include "scene/settings.h"

namespace ears {

// `perspective` (and `thinlens`, read as a pinhole with a warning).
void readSensor(const Properties& sensor, CameraDesc& desc);
void readFilm(const Properties& film, FilmSettings& out);
void readReconstructionFilter(const Properties& rfilter, FilmSettings& out);
void readSampler(const Properties& sampler, SamplerSettings& out);

const std::vector<std::string>& knownIntegratorTypes();
// Integrators that only wrap another one (Mitsuba's `moment`); the loader unwraps them.
bool isIntegratorWrapper(const std::string& type);
void readIntegrator(const Properties& integrator, IntegratorSettings& out);

}  // namespace ears
