// Skin weights of a rest mesh: heat diffusion from the bones (Baran & Popović 2007) kept
// inside each body part, rigid distal phalanges, a forearm twist, at most four bones a vertex.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "raytrace/vec.h"
#include "scene/skeleton.h"

namespace ph::scene {

inline constexpr int kMaxInfluences = 4;

// Per vertex: up to four bones and their weights, sorted by decreasing weight (unused slots
// weight 0, bone equal to slot 0's), non-negative, summing to 1.
struct SkinWeights {
  std::vector<std::array<uint8_t, kMaxInfluences>> bones;
  std::vector<std::array<float, kMaxInfluences>> weights;
};

struct SkinWeightOptions {
  // c of Baran & Popović's H_jj = c / d(j)², the pull of a vertex toward its own bone against
  // the smoothing of the Laplacian (dimensionless). Their value is 1, which lets a blend reach
  // about 1.6 limb radii either side of a joint (10 %–90 %); 2.5 narrows that to about one
  // radius, the anatomy's blend zone.
  double heat_constant = 2.5;
  // Jacobi steps of neighbour averaging applied to each bone's source p_i before the solve:
  // the body parts' borders on the mesh are ragged at the scale of its triangles, and the
  // weights' isolines would follow them. Each step spreads a border by about one edge.
  int source_smoothing_iterations = 8;
  // Distances to the bone below this are clamped (m), so a vertex on a bone axis (a cap) does
  // not dominate its neighbours.
  double min_bone_distance_m = 0.002;
  // The distal phalanx (thumb: beyond the IP) is rigid on its bone from this far past the DIP
  // along the bone (m); the blend into the middle phalanx ends there and starts one joint
  // radius before it.
  double rigid_distal_offset_m = 0.002;
  // A finger's vertices take no palm weight beyond this many MCP joint radii past the knuckle,
  // and the palm takes no finger weight more than this many radii behind it (dimensionless).
  double knuckle_cutoff_radii = 1.0;
  // The forearm twist: along the elbow → wrist segment, pronation (bone 4) takes the forearm's
  // weight progressively from this fraction of the way to that one; before it elbow flexion
  // (bone 3) carries the skin (dimensionless, 0 at the elbow, 1 at the wrist).
  double twist_start = 0.1;
  double twist_end = 0.9;
  // Joint radius used where the mesh gives none (a joint with no vertices near it), m.
  double default_joint_radius_m = 0.008;
  // Subtracted from every weight (floored at 0) before the four largest are kept and
  // renormalised: the long tails of the diffusion vanish continuously, so more vertices are
  // rigid and skinning is faster, with no step in the weights (dimensionless).
  double min_weight = 0.01;
};

// Weights from the rest mesh and the rest-pose bone segments
// (ComputeBoneSegments(model, RestPose(model))). positions: vertices in K, m; indices:
// triangles (3 per face); bone_hint: per vertex the bone 0..27 whose body part it belongs to
// (as BuildArmMeshes fills it). Weights go to the carrier of a stack of joints at one origin
// (shoulder 0/1/2 → 2, wrist 5/6 → 6, thumb CMC 7/8 → 8, MCP abduction/flexion → flexion),
// except the forearm, which blends elbow flexion 3 into pronation 4 from elbow to wrist.
// Throws ph::Error on sizes that disagree, an index out of range or a hint ≥ kNumBones.
SkinWeights ComputeSkinWeights(const std::vector<raytrace::Vec3>& positions,
                               const std::vector<uint32_t>& indices,
                               const std::vector<uint8_t>& bone_hint,
                               const std::array<BoneSegment, kNumBones>& rest_segments,
                               const SkinWeightOptions& options = {});

// The digit 1..5 (thumb..little) a bone moves, 0 for the arm, the palm and the base.
int DigitOfBone(int bone);

// The bone a vertex of body part `hint` is bound to: the carrier of its stack (see above; the
// forearm's part is pronation, 4, before the twist is split off).
int SkinBoneOfHint(int hint, const std::array<BoneSegment, kNumBones>& rest_segments);

// Whether a vertex of body part `hint` may take weight from `bone` at all: its own part, the
// parts it shares a joint with, never another digit (used by the tests as the no-bleeding rule).
bool MayInfluence(int hint, int bone, const std::array<BoneSegment, kNumBones>& rest_segments);

}  // namespace ph::scene
