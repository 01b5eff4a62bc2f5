// The skin's relief: its analytic gradient against central differences, the grooves where the
// anatomy puts them and as deep as asked, the kinds switched off, and bad options rejected
// (in TOML at their file, line and column).
#include "scene/skin_relief.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "config/scene_config.h"
#include "core/error.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

// Only the knuckles' and joints' grooves: no palm lines, no noise.
SkinReliefOptions GroovesOnly() {
  SkinReliefOptions o;
  o.palm_line_depth_m = 0;
  o.pore_depth_m = 0;
  o.fine_depth_m = 0;
  o.dorsal_count = 3;  // one groove right over the joint
  return o;
}

TEST(SkinRelief, AnalyticGradientMatchesCentralDifferences) {
  for (const solver::Side side : {solver::Side::kRight, solver::Side::kLeft}) {
    const solver::ArmModel model(solver::ArmModelOptions{}, side);
    const SkinRelief relief(model, SkinReliefOptions{});
    // Points all over the hand: the box of the joints' crease sites, 2 cm larger.
    Vec3 lo(1e9f), hi(-1e9f);
    for (const auto& s : relief.sites()) {
      lo = Min(lo, s.centre - Vec3(0.02f));
      hi = Max(hi, s.centre + Vec3(0.02f));
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0, 1);
    // Small: the noises' cubic fade has a second derivative that jumps at their cells' faces,
    // which a larger step (2e-5 m against 0.25 mm cells) turns into errors of 0.04.
    constexpr float kStep = 3e-6f;
    int steep = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec3 p(lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
                   lo.z + u(rng) * (hi.z - lo.z));
      Vec3 g;
      relief.Height(p, &g);
      Vec3 fd;
      for (int a = 0; a < 3; ++a) {
        Vec3 ph = p, pl = p;
        ph[a] += kStep;
        pl[a] -= kStep;
        fd[a] = (relief.Height(ph, nullptr) - relief.Height(pl, nullptr)) / (ph[a] - pl[a]);
      }
      ASSERT_LT(raytrace::Length(g - fd), 0.01f + 0.03f * raytrace::Length(fd))
          << "at (" << p.x << ", " << p.y << ", " << p.z << "): analytic (" << g.x << ", " << g.y
          << ", " << g.z << "), differences (" << fd.x << ", " << fd.y << ", " << fd.z << ")";
      if (raytrace::Length(fd) > 0.2f) ++steep;
    }
    // The comparison covered real slopes: creases and pores, not only flat skin.
    EXPECT_GT(steep, 200);
  }
}

TEST(SkinRelief, GroovesSitOverTheJointsAsDeepAsAsked) {
  const SkinReliefOptions o = GroovesOnly();
  for (const solver::Side side : {solver::Side::kRight, solver::Side::kLeft}) {
    const solver::ArmModel model(solver::ArmModelOptions{}, side);
    const SkinRelief relief(model, o);
    // Thumb MCP and IP, and MCP, PIP and DIP of four fingers.
    ASSERT_EQ(relief.sites().size(), 14u);
    for (const auto& s : relief.sites()) {
      if (s.joint != 9 && s.joint != 10) {
        // The back of a finger faces up at the rest pose (a hand palm down above the keys) over
        // the MCP and the PIP; the curled distal phalanx's faces forward more than up.
        const bool dip = (s.joint - solver::FingerFirstJoint(2)) % 4 == 3;
        EXPECT_GT(s.dorsal.y, dip ? 0.0f : 0.5f) << "joint " << s.joint;
      }
      if (s.mcp) continue;
      const float r = 0.008f;  // the skin over a joint, about a finger's half-thickness out
      const Vec3 back = s.centre + r * s.dorsal, palm = s.centre - r * s.dorsal;
      // The middle of three wrinkles, full depth, right over the joint; shallower between two.
      EXPECT_NEAR(relief.Height(back, nullptr), -o.dorsal_depth_m, 1e-8f) << "joint " << s.joint;
      EXPECT_GT(relief.Height(back + 0.5f * o.dorsal_spacing_m * s.axis, nullptr),
                -0.5f * o.dorsal_depth_m);
      // A flexion crease on the palm's side (a PIP's pair lies 0.5 mm either side of it).
      const float at = s.palm_offset.back();
      EXPECT_NEAR(relief.Height(palm + at * s.axis, nullptr), -o.palmar_depth_m, 2e-6f);
      // Nothing on the side of the finger, nor a few millimetres along it.
      const Vec3 across = Cross(s.axis, s.dorsal);
      EXPECT_EQ(relief.Height(s.centre + r * across, nullptr), 0);
      EXPECT_EQ(relief.Height(back + 0.005f * s.axis, nullptr), 0);
    }
  }
}

TEST(SkinRelief, KindsWithZeroDepthAreLeftOut) {
  SkinReliefOptions o;
  o.dorsal_depth_m = o.mcp_depth_m = o.palmar_depth_m = o.palm_line_depth_m = 0;
  o.pore_depth_m = o.fine_depth_m = 0;
  const solver::ArmModel model(solver::ArmModelOptions{}, solver::Side::kRight);
  const SkinRelief flat(model, o);
  EXPECT_TRUE(flat.sites().empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    Vec3 g(1);
    EXPECT_EQ(flat.Height(p, &g), 0);
    EXPECT_EQ(raytrace::LengthSquared(g), 0);
  }
  // Pores alone stay within their depth.
  o.pore_depth_m = 4e-5f;
  const SkinRelief pores(model, o);
  for (int i = 0; i < 1000; ++i) {
    const float h = pores.Height(Vec3(u(rng), u(rng), u(rng)), nullptr);
    EXPECT_LE(h, 0);
    EXPECT_GE(h, -4e-5f);
  }
}

TEST(SkinRelief, BadOptionsAreRejected) {
  SkinReliefOptions o;
  o.dorsal_depth_m = 0.002f;
  EXPECT_THROW(ValidateSkinRelief(o), Error);
  o = SkinReliefOptions{};
  o.dorsal_spacing_m = 0.3f * o.dorsal_width_m;
  EXPECT_THROW(ValidateSkinRelief(o), Error);
  o = SkinReliefOptions{};
  o.mcp_count = 7;
  EXPECT_THROW(ValidateSkinRelief(o), Error);
  EXPECT_NO_THROW(ValidateSkinRelief(SkinReliefOptions{}));
}

std::string ErrorOf(const std::string& text) {
  try {
    config::ParseSceneOptions(text, "look.toml", ".");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(SkinRelief, TomlKeysReadAndBadValuesNameTheirPlace) {
  const SceneOptions o = config::ParseSceneOptions(
      "[player.skin.relief]\nenabled = false\ndorsal_depth_m = 0.00025\n", "look.toml", ".");
  EXPECT_FALSE(o.skin_relief.enabled);
  EXPECT_EQ(o.skin_relief.dorsal_depth_m, 0.00025f);
  EXPECT_EQ(ErrorOf("[player.skin.relief]\ndorsal_depth_m = 0.01\n").rfind("look.toml:2:18:", 0),
            0u);
  EXPECT_EQ(ErrorOf("[player.skin.relief]\npores = 1\n").rfind("look.toml:2:1:", 0), 0u);
  // A spacing below half the width: the table's place.
  EXPECT_EQ(ErrorOf("[player.skin.relief]\ndorsal_spacing_m = 0.0001\n").rfind("look.toml:1:1:", 0),
            0u);
}

}  // namespace
}  // namespace ph::scene
