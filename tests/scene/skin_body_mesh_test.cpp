// Tests of skin weights and skinning on the real arm meshes (BuildArmMeshes): normalised
// weights that never cross from one finger to another, the rest pose returned bit for bit, and
// fingertip pads that stay on the skinned surface over 200 random poses of each arm.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "scene/body_mesh.h"
#include "scene/mesh_check.h"
#include "scene/skinning.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

Eigen::Vector3d V(const Vec3& v) {
  return {v.x, v.y, v.z};
}

struct Arm {
  explicit Arm(solver::Side side)
      : model(solver::ArmModelOptions{}, side),
        segments(ComputeBoneSegments(model, RestPose(model))),
        rest(ComputeBonePoses(model, RestPose(model))),
        meshes(BuildArmMeshes(model)),
        skin(ComputeSkinWeights(meshes.skin.positions, meshes.skin.indices, meshes.skin.bone_hint,
                                segments)),
        sleeve(ComputeSkinWeights(meshes.sleeve.positions, meshes.sleeve.indices,
                                  meshes.sleeve.bone_hint, segments)) {}
  solver::ArmModel model;
  std::array<BoneSegment, kNumBones> segments;
  BonePoses rest;
  ArmMeshes meshes;
  SkinWeights skin, sleeve;
};

const Arm& GetArm(solver::Side side) {
  static const Arm right(solver::Side::kRight);
  static const Arm left(solver::Side::kLeft);
  return side == solver::Side::kRight ? right : left;
}

constexpr solver::Side kSides[] = {solver::Side::kRight, solver::Side::kLeft};

void ExpectSoundWeights(const SkinWeights& w, const BodyMesh& mesh, const Arm& arm) {
  ASSERT_EQ(w.weights.size(), mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const int digit = DigitOfBone(SkinBoneOfHint(mesh.bone_hint[v], arm.segments));
    float sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      const float x = w.weights[v][i];
      EXPECT_GE(x, 0.0f);
      sum += x;
      if (x == 0) continue;
      const int b = w.bones[v][i];
      // No finger vertex takes weight from another finger's bones.
      const int other = DigitOfBone(b);
      EXPECT_TRUE(digit == 0 || other == 0 || other == digit)
          << "vertex " << v << " of digit " << digit << " has bone " << b;
      EXPECT_TRUE(MayInfluence(mesh.bone_hint[v], b, arm.segments)) << v << " bone " << b;
    }
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }
}

TEST(SkinBodyMesh, WeightsAreNormalisedAndStayInTheirPart) {
  for (solver::Side side : kSides) {
    const Arm& arm = GetArm(side);
    ExpectSoundWeights(arm.skin, arm.meshes.skin, arm);
    ExpectSoundWeights(arm.sleeve, arm.meshes.sleeve, arm);
    // The sleeve hangs on the upper arm, the forearm and the base only.
    for (const auto& bones : arm.sleeve.bones) {
      for (uint8_t b : bones)
        EXPECT_TRUE(b == 2 || b == 3 || b == 4 || b == kBaseBone) << static_cast<int>(b);
    }
  }
}

TEST(SkinBodyMesh, RestPoseReturnsTheRestMeshBitForBit) {
  for (solver::Side side : kSides) {
    const Arm& arm = GetArm(side);
    const BonePoses t =
        ComputeSkinningTransforms(arm.rest, ComputeBonePoses(arm.model, RestPose(arm.model)));
    for (SkinningMethod method : {SkinningMethod::kDualQuaternion, SkinningMethod::kLinearBlend}) {
      for (const auto& [mesh, w] :
           {std::pair(&arm.meshes.skin, &arm.skin), std::pair(&arm.meshes.sleeve, &arm.sleeve)}) {
        const Skinner skinner(mesh->positions, mesh->normals, *w, method);
        std::vector<Vec3> p, n;
        skinner.Apply(t, &p, &n);
        ASSERT_EQ(p.size(), mesh->positions.size());
        EXPECT_EQ(std::memcmp(p.data(), mesh->positions.data(), p.size() * sizeof(Vec3)), 0);
        EXPECT_EQ(std::memcmp(n.data(), mesh->normals.data(), n.size() * sizeof(Vec3)), 0);
      }
    }
  }
}

// 200 random poses within the joint limits: each fingertip pad p_KP stays within 1 mm of the
// skinned surface (the requirement), the nearest vertex of its distal phalanx keeps its
// rest distance (the region is rigid), and the normals stay unit.
TEST(SkinBodyMesh, FingertipPadsStayOnTheSkinInEveryPose) {
  for (solver::Side side : kSides) {
    const Arm& arm = GetArm(side);
    const BodyMesh& skin = arm.meshes.skin;
    const Skinner skinner(skin.positions, skin.normals, arm.skin);
    // The triangles of each distal phalanx, and each pad's nearest-vertex distance at rest.
    std::array<std::vector<uint32_t>, 5> distal;
    std::array<double, 5> rest_vertex;
    solver::ArmData data;
    solver::ForwardKinematics(arm.model, RestPose(arm.model), &data);
    for (int f = 0; f < 5; ++f) {
      const int bone = solver::FingerFirstJoint(f + 1) + 3;
      for (std::size_t i = 0; i < skin.indices.size(); i += 3) {
        if (skin.bone_hint[skin.indices[i]] == bone &&
            skin.bone_hint[skin.indices[i + 1]] == bone &&
            skin.bone_hint[skin.indices[i + 2]] == bone)
          distal[f].insert(distal[f].end(),
                           {skin.indices[i], skin.indices[i + 1], skin.indices[i + 2]});
      }
      ASSERT_GT(distal[f].size(), 300u);
      rest_vertex[f] = 1e9;
      for (uint32_t i : distal[f])
        rest_vertex[f] = std::min(rest_vertex[f], (V(skin.positions[i]) - data.p_KP[f]).norm());
    }
    std::mt19937 rng(side == solver::Side::kRight ? 5 : 6);
    std::vector<Vec3> p, n;
    double worst_surface = 0, worst_vertex_change = 0, worst_normal = 0;
    for (int trial = 0; trial < 200; ++trial) {
      solver::JointVector q;
      for (int j = 0; j < solver::kNumJoints; ++j)
        q[j] = arm.model.lower()[j] +
               (rng() + 0.5) / 4294967296.0 * (arm.model.upper()[j] - arm.model.lower()[j]);
      skinner.Apply(ComputeSkinningTransforms(arm.rest, ComputeBonePoses(arm.model, q)), &p, &n);
      solver::ForwardKinematics(arm.model, q, &data);
      for (int f = 0; f < 5; ++f) {
        IndexedMesh m;
        for (std::size_t i = 0; i < distal[f].size(); i += 3) {
          const uint32_t base = static_cast<uint32_t>(m.positions.size());
          for (int c = 0; c < 3; ++c)
            m.positions.push_back(V(p[distal[f][i + c]]));
          m.triangles.push_back({base, base + 1, base + 2});
        }
        worst_surface = std::max(worst_surface, FindClosestPoint(m, data.p_KP[f]).distance);
        double nearest = 1e9;
        for (uint32_t i : distal[f])
          nearest = std::min(nearest, (V(p[i]) - data.p_KP[f]).norm());
        worst_vertex_change = std::max(worst_vertex_change, std::abs(nearest - rest_vertex[f]));
      }
      for (const Vec3& v : n)
        worst_normal =
            std::max(worst_normal, std::abs(static_cast<double>(raytrace::Length(v)) - 1));
    }
    EXPECT_LT(worst_surface, 1e-3);
    EXPECT_LT(worst_vertex_change, 1e-5);
    EXPECT_LT(worst_normal, 1e-5);
  }
}

}  // namespace
}  // namespace ph::scene
