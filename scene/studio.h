// The studio around the piano: key, fill and rim softboxes, the environment and a floor.
#pragma once

#include "raytrace/scene.h"
#include "scene/look.h"
#include "solver/keyboard.h"

namespace ph::scene {

// The keyboard centre in K (m): the middle of the 88 keys' span, on the white tops, half the
// white-key length behind the front edge. Softbox positions are relative to it.
Eigen::Vector3d KeyboardCentre(const solver::Keyboard& keyboard);

// Adds the softboxes (rectangle lights), the environment and the floor to `scene`, the rig
// placed relative to `keyboard`'s centre in K, and K in W by X_WK.
void AddStudio(const StudioOptions& options, const solver::Keyboard& keyboard,
               const raytrace::Transform& X_WK, raytrace::Scene* scene);
// The same around solver::DefaultKeyboard().
void AddStudio(const StudioOptions& options, const raytrace::Transform& X_WK,
               raytrace::Scene* scene);

}  // namespace ph::scene
