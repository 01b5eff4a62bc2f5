// The rest-pose meshes of one arm: the skin of hand and forearm, the five fingernails and the
// shirt sleeve, built from the arm model alone (no external asset).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "raytrace/vec.h"
#include "solver/arm_model.h"

namespace ph::scene {

// How the meshes are built. Lengths in metres. BuildArmMeshes throws ph::Error on values it
// cannot honour (non-finite, non-positive, out of the documented range).
struct BodyMeshOptions {
  double cell_m = 0.0004;  // polygonisation cell in the hand (issue: below 0.5 mm); 0.1–2 mm
  // Along the forearm, proximal of the wrist, the grid's cells grow to this many times cell_m
  // along the arm (the surface there is nearly parallel to the arm and mostly under the sleeve).
  double forearm_cell_factor = 4.0;  // 1–8
  // Triangles of the skin after quadric edge-collapse decimation (hand and forearm).
  int skin_triangles = 40000;  // >= 2000
  // The sleeve's cuff edge, as a fraction of the forearm from the elbow (0 elbow, 1 wrist).
  double sleeve_end_fraction = 0.5;  // 0.2–0.8
  // The skin continues this far into the sleeve past the cuff edge before its rounded cap.
  double skin_into_sleeve_m = 0.045;  // 0.02–0.1
  double sleeve_thickness_m = 0.002;  // cloth thickness, outer to inner surface; 0.5–5 mm
  double sleeve_clearance_m = 0.006;  // inner sleeve surface to the widest skin inside; >= 1 mm
  double cuff_height_m = 0.035;       // the rolled cuff along the arm
  double cuff_thickness_m = 0.005;    // how far the rolled cuff stands proud of the sleeve
  double sleeve_fold_m = 0.0035;      // amplitude of the cloth's folds; below the clearance
  double nail_height_m = 0.0005;      // nail plate above the skin at its centre
};

// A closed triangle mesh in K at the rest pose RestPose(model), metres; normals unit, outward.
struct BodyMesh {
  std::vector<raytrace::Vec3> positions;
  std::vector<raytrace::Vec3> normals;
  std::vector<uint32_t> indices;   // 3 per triangle, counter-clockwise seen from outside
  std::vector<uint8_t> bone_hint;  // per vertex: the bone (scene/skeleton.h numbering, 0..27) whose
                                   // body part (primitive) the vertex belongs to — the seed for
                                   // skin weights
};

struct ArmMeshes {
  BodyMesh
      skin;  // hand and forearm (and as much upper arm as the sleeve needs), one closed surface
  std::array<BodyMesh, 5> nails;  // fingers 1..5 at index 0..4; each rigid on its distal bone
                                  // (all bone_hint equal)
  BodyMesh sleeve;                // shirt sleeve with a cuff, shoulder to mid-forearm, skinned like
                                  // the skin
};

// Builds the meshes of `model`'s arm (either side: the left is the mirror image of the right
// through x = placement.centre_x_m, same triangle count, winding kept outward). Deterministic.
// Throws ph::Error on options it cannot honour.
ArmMeshes BuildArmMeshes(const solver::ArmModel& model, const BodyMeshOptions& options = {});

}  // namespace ph::scene
