// World-space bounds of a loaded scene, given to the lights that need them (directional and
// environment lights: their sampling disc and their power for light selection). Shared by the Hydra
// XML loader and the glTF path (buildScene) so that both accept and reject the same scenes.
#pragma once
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/render/scene.h"

namespace hf {

// Largest |coordinate| of a world-space position the renderer accepts: beyond it, squared distances
// (and an environment light's power, ~ radius^2) overflow single precision.
constexpr float kMaxSceneCoordinate = 1e18f;

// Computes the bounds of every instance and area-light triangle, calls Light::preprocess on each
// light and checks that every light's power is a finite non-negative number. Errors: a position
// beyond kMaxSceneCoordinate (at `where`), a light whose power overflows (at lightLocs[i] where
// given, else `where`).
void preprocessLightsWithBounds(Scene& scene, const SourceLoc& where, const std::vector<SourceLoc>& lightLocs);

}  // namespace hf
