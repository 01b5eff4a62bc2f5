// Tests of the skin weights: normalisation, heat-diffusion blends of known shape, the rigid
// distal phalanx, no bleeding between fused fingers, the knuckle cut-off and the forearm twist.
#include "scene/skin_weights.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "tests/scene/skin_test_meshes.h"

namespace ph::scene {
namespace {

using testing::AppendTube;
using testing::ModelArmMesh;
using testing::TestMesh;
using testing::ToEigen;

// Segments of a straight finger along +x from the origin: proximal 12 on [0, 0.04], middle 13
// on [0.04, 0.07], distal 14 on [0.07, 0.09]; the palm (6) behind it on [−0.06, 0].
std::array<BoneSegment, kNumBones> StraightFingerSegments() {
  std::array<BoneSegment, kNumBones> s;
  for (int b = 0; b < kNumBones; ++b)
    s[b].carrier = b;
  s[11].carrier = 12;
  auto set = [&](int b, double x0, double x1) {
    s[b].head = Eigen::Vector3d(x0, 0, 0);
    s[b].tail = Eigen::Vector3d(x1, 0, 0);
  };
  set(6, -0.06, 0.0);
  set(11, 0.0, 0.04);
  set(12, 0.0, 0.04);
  set(13, 0.04, 0.07);
  set(14, 0.07, 0.09);
  return s;
}

// A straight finger tube of radius 8 mm on those segments, hinted by x.
TestMesh StraightFinger(double y_offset = 0.0, int first_bone = 11) {
  TestMesh m;
  AppendTube(
      {Eigen::Vector3d(-0.03, y_offset, 0), Eigen::Vector3d(0.09, y_offset, 0)},
      Eigen::Vector3d::UnitZ(), 0.001, 24, 0.0, [](double) { return 0.008; },
      [&](double a) {
        const double x = a - 0.03;
        if (x < 0) return 6;
        if (x < 0.04) return first_bone + 1;
        if (x < 0.07) return first_bone + 2;
        return first_bone + 3;
      },
      &m);
  return m;
}

void ExpectNormalised(const SkinWeights& w, std::size_t n) {
  ASSERT_EQ(w.bones.size(), n);
  ASSERT_EQ(w.weights.size(), n);
  for (std::size_t v = 0; v < n; ++v) {
    float sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      EXPECT_GE(w.weights[v][i], 0.0f) << v;
      EXPECT_LT(w.bones[v][i], kNumBones) << v;
      if (i > 0) {
        EXPECT_LE(w.weights[v][i], w.weights[v][i - 1]) << v;
      }
      sum += w.weights[v][i];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-6f) << v;
  }
}

// The weight of `bone` at vertex v (0 when not among its influences).
float WeightOf(const SkinWeights& w, std::size_t v, int bone) {
  float x = 0;
  for (int i = 0; i < kMaxInfluences; ++i)
    x += w.bones[v][i] == bone ? w.weights[v][i] : 0.0f;
  return x;
}

TEST(SkinWeights, HeatDiffusionBlendsAcrossTheJointOverAboutItsRadius) {
  const TestMesh m = StraightFinger();
  const std::array<BoneSegment, kNumBones> s = StraightFingerSegments();
  const SkinWeights w = ComputeSkinWeights(m.positions, m.indices, m.bone_hint, s);
  ExpectNormalised(w, m.positions.size());
  // Along the PIP (x = 0.04): about half and half at the joint, monotone, and rigid a few
  // radii away. The tube is symmetric about the joint but for the one ring the hint rounds.
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const float x = m.positions[v].x;
    const float w13 = WeightOf(w, v, 13);
    if (std::abs(x - 0.04f) < 0.0005f) {
      EXPECT_NEAR(w13, 0.5f, 0.1f) << x;
    }
    if (x > 0.015f && x < 0.0375f) {
      EXPECT_GT(WeightOf(w, v, 12), 0.5f) << x;
    }
    if (x > 0.017f && x < 0.023f) {
      EXPECT_GT(WeightOf(w, v, 12), 0.95f) << x;
    }
    // The middle phalanx is under four radii long: both blends reach into its middle.
    if (x > 0.054f && x < 0.056f) {
      EXPECT_GT(w13, 0.93f) << x;
    }
    // The MCP has the palm behind it: beyond one radius the finger takes none of it.
    if (x > 0.0081f) {
      EXPECT_EQ(WeightOf(w, v, 6), 0.0f) << x;
    }
    // The stack's first joint (MCP abduction) never carries skin.
    EXPECT_EQ(WeightOf(w, v, 11), 0.0f);
  }
  // Monotone: the middle phalanx's weight on the ring vertices never falls along the PIP blend.
  float last = 0;
  for (std::size_t v = 0; v + 2 < m.positions.size(); v += 24) {
    const float x = m.positions[v].x;
    if (x < 0.02f || x > 0.065f) continue;
    const float w13 = WeightOf(w, v, 13) + WeightOf(w, v, 14);
    EXPECT_GE(w13, last - 1e-4f) << x;
    last = w13;
  }
}

TEST(SkinWeights, DistalPhalanxIsRigidPastTheDip) {
  const TestMesh m = StraightFinger();
  const SkinWeights w =
      ComputeSkinWeights(m.positions, m.indices, m.bone_hint, StraightFingerSegments());
  int rigid = 0;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (m.positions[v].x >= 0.07f + 0.002f) {
      EXPECT_EQ(w.bones[v][0], 14);
      EXPECT_EQ(w.weights[v][0], 1.0f);
      ++rigid;
    }
    // The blend zone reaches about one and a half radii (8 mm) before the DIP.
    if (m.positions[v].x < 0.07f - 0.012f) {
      EXPECT_LT(WeightOf(w, v, 14), 0.05f);
    }
  }
  EXPECT_GT(rigid, 24 * 15);
}

TEST(SkinWeights, FusedFingersDoNotBleed) {
  // Index (11..14) and middle (15..18) fingers side by side and stitched along their whole
  // length: heat would cross the seam, the weights must not.
  TestMesh m = StraightFinger(0.0, 11);
  const std::size_t n_index = m.positions.size();
  TestMesh middle = StraightFinger(0.016, 15);
  const uint32_t off = static_cast<uint32_t>(n_index);
  for (std::size_t i = 0; i < middle.positions.size(); ++i) {
    m.positions.push_back(middle.positions[i]);
    m.normals.push_back(middle.normals[i]);
    m.bone_hint.push_back(middle.bone_hint[i]);
  }
  for (uint32_t i : middle.indices)
    m.indices.push_back(i + off);
  // Stitch: side 18 of each index ring (+y, touching) to side 6 of the middle ring (−y).
  const uint32_t rings = static_cast<uint32_t>((n_index - 2) / 24);
  for (uint32_t r = 0; r + 1 < rings; ++r) {
    const uint32_t a = r * 24 + 18, b = a + 24;
    const uint32_t c = off + r * 24 + 6, d = c + 24;
    m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
  }
  std::array<BoneSegment, kNumBones> s = StraightFingerSegments();
  for (int b = 15; b <= 18; ++b) {
    s[b] = s[b - 4];
    s[b].head.y() = s[b].tail.y() = 0.016;
    s[b].carrier = b == 15 ? 16 : b;
  }
  const SkinWeights w = ComputeSkinWeights(m.positions, m.indices, m.bone_hint, s);
  ExpectNormalised(w, m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const int digit = DigitOfBone(SkinBoneOfHint(m.bone_hint[v], s));
    for (int i = 0; i < kMaxInfluences; ++i) {
      if (w.weights[v][i] == 0) continue;
      const int other = DigitOfBone(w.bones[v][i]);
      EXPECT_TRUE(other == 0 || digit == 0 || other == digit) << v;
      EXPECT_TRUE(MayInfluence(m.bone_hint[v], w.bones[v][i], s)) << v;
    }
  }
}

TEST(SkinWeights, ModelArmFollowsTheAnatomy) {
  for (solver::Side side : {solver::Side::kRight, solver::Side::kLeft}) {
    const solver::ArmModel model(solver::ArmModelOptions{}, side);
    const std::array<BoneSegment, kNumBones> s = ComputeBoneSegments(model, RestPose(model));
    const TestMesh m = ModelArmMesh(model);
    const SkinWeights w = ComputeSkinWeights(m.positions, m.indices, m.bone_hint, s);
    ExpectNormalised(w, m.positions.size());
    const BoneSegment& f = s[4];
    const double forearm = (f.tail - f.head).norm();
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      for (int i = 0; i < kMaxInfluences; ++i) {
        if (w.weights[v][i] == 0) continue;
        const int b = w.bones[v][i];
        EXPECT_TRUE(MayInfluence(m.bone_hint[v], b, s)) << v << " bone " << b;
        // The stacks' first joints carry nothing (3 only by the twist).
        for (int stacked : {0, 1, 5, 7, 11, 15, 19, 23})
          EXPECT_NE(b, stacked) << v;
      }
      // The forearm twist: elbow flexion at the elbow, pronation at the wrist.
      const int sb = SkinBoneOfHint(m.bone_hint[v], s);
      if (sb == 4) {
        const double t =
            (ToEigen(m.positions[v]) - f.head).dot(f.tail - f.head) / (forearm * forearm);
        if (t > 0.3 && t < 0.7) {
          EXPECT_GT(WeightOf(w, v, 3), 0.1f) << t;
          EXPECT_GT(WeightOf(w, v, 4), 0.1f) << t;
        }
        if (t > 0.15 && t < 0.2) {
          EXPECT_GT(WeightOf(w, v, 3), WeightOf(w, v, 4)) << t;
        }
        if (t > 0.8 && t < 0.85) {
          EXPECT_LT(WeightOf(w, v, 3), WeightOf(w, v, 4)) << t;
        }
      }
    }
  }
}

TEST(SkinWeights, BadInputThrows) {
  const TestMesh m = StraightFinger();
  const std::array<BoneSegment, kNumBones> s = StraightFingerSegments();
  std::vector<uint8_t> hint = m.bone_hint;
  hint[3] = kNumBones;
  EXPECT_THROW(ComputeSkinWeights(m.positions, m.indices, hint, s), Error);
  hint.pop_back();
  EXPECT_THROW(ComputeSkinWeights(m.positions, m.indices, hint, s), Error);
  std::vector<uint32_t> indices = m.indices;
  indices[5] = static_cast<uint32_t>(m.positions.size());
  EXPECT_THROW(ComputeSkinWeights(m.positions, indices, m.bone_hint, s), Error);
  indices.pop_back();
  EXPECT_THROW(ComputeSkinWeights(m.positions, indices, m.bone_hint, s), Error);
  std::vector<raytrace::Vec3> p = m.positions;
  p[7].y = std::nanf("");
  EXPECT_THROW(ComputeSkinWeights(p, m.indices, m.bone_hint, s), Error);
  EXPECT_TRUE(ComputeSkinWeights({}, {}, {}, s).bones.empty());
}

}  // namespace
}  // namespace ph::scene
