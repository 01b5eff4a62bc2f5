// What the glTF export shows beyond the skeletons, made from the scene's own parts: the skinned
// skin and sleeve and the rigid nails of each arm, the piano's key meshes, the camera presets
// framing the keys a motion plays, and materials approximating the look.
#pragma once

#include "scene/body_mesh.h"
#include "scene/gltf_export.h"
#include "scene/look.h"
#include "scene/skin_weights.h"

namespace ph::scene {

struct GltfContentOptions {
  SceneOptions look;           // materials, piano, camera presets (config/scene/*.toml)
  BodyMeshOptions mesh;        // the arm meshes, as the renderer builds them
  SkinWeightOptions weights;   // their skin weights
  bool arm_meshes = true;      // false: skeletons only (fast; no meshes built)
  double aspect = 16.0 / 9.0;  // the cameras' width / height
};

// A metallic-roughness approximation of a path-tracer material: the base colour (a texture's
// mean colour), its roughness; conductors metallic.
GltfMaterial ToGltfMaterial(const MaterialSpec& spec);

// Builds the meshes (seconds: polygonising and weighting both arms), key meshes and the four
// camera presets. Throws ph::Error on options the parts cannot honour.
GltfContent BuildGltfContent(const solver::Motion& motion, const solver::ArmModel& left,
                             const solver::ArmModel& right, const solver::Keyboard& keyboard,
                             const GltfContentOptions& options = {});

}  // namespace ph::scene
