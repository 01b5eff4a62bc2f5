// Tests of the arm-model TOML loader: the shipped files, defaults, and located errors.
#include "config/arm_model_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/test_util.h"

namespace ph::config {
namespace {

using solver::ArmModelOptions;

std::filesystem::path HandDir() {
  return testing::SourceDir() / "config" / "hand";
}

// Every number of two option sets, side by side.
void ExpectSameOptions(const ArmModelOptions& a, const ArmModelOptions& b) {
  EXPECT_EQ(a.hand_length_mm, b.hand_length_mm);
  EXPECT_EQ(a.hand_breadth_ratio, b.hand_breadth_ratio);
  EXPECT_EQ(a.stature_m, b.stature_m);
  EXPECT_EQ(a.upper_arm_ratio, b.upper_arm_ratio);
  EXPECT_EQ(a.forearm_ratio, b.forearm_ratio);
  EXPECT_EQ(a.pad_back_ratio, b.pad_back_ratio);
  EXPECT_EQ(a.pad_depth_ratio, b.pad_depth_ratio);
  EXPECT_EQ(a.prior_covariance, b.prior_covariance);
  const auto& p = a.placement;
  const auto& q = b.placement;
  EXPECT_EQ(p.centre_x_m, q.centre_x_m);
  EXPECT_EQ(p.bench_distance_m, q.bench_distance_m);
  EXPECT_EQ(p.bench_height_m, q.bench_height_m);
  EXPECT_EQ(p.keyboard_height_m, q.keyboard_height_m);
  EXPECT_EQ(p.seated_shoulder_height_ratio, q.seated_shoulder_height_ratio);
  EXPECT_EQ(p.shoulder_half_breadth_ratio, q.shoulder_half_breadth_ratio);
  const auto& s = a.thumb;
  const auto& t = b.thumb;
  for (auto [x, y] : {std::pair{s.cmc_distal_ratio, t.cmc_distal_ratio},
                      {s.cmc_radial_ratio, t.cmc_radial_ratio},
                      {s.cmc_palmar_ratio, t.cmc_palmar_ratio},
                      {s.yaw_deg, t.yaw_deg},
                      {s.pitch_deg, t.pitch_deg},
                      {s.roll_deg, t.roll_deg},
                      {s.cmc_axis_offset_ratio, t.cmc_axis_offset_ratio},
                      {s.metacarpal_ratio, t.metacarpal_ratio},
                      {s.proximal_ratio, t.proximal_ratio},
                      {s.distal_ratio, t.distal_ratio}}) {
    EXPECT_EQ(x, y);
  }
  for (int k = 0; k < 4; ++k) {
    const auto& f = a.fingers[k];
    const auto& g = b.fingers[k];
    EXPECT_EQ(f.metacarpal_ratio, g.metacarpal_ratio) << k;
    EXPECT_EQ(f.proximal_ratio, g.proximal_ratio) << k;
    EXPECT_EQ(f.middle_ratio, g.middle_ratio) << k;
    EXPECT_EQ(f.distal_ratio, g.distal_ratio) << k;
    EXPECT_EQ(f.mcp_offset_ratio, g.mcp_offset_ratio) << k;
    EXPECT_EQ(f.fan_deg, g.fan_deg) << k;
    EXPECT_EQ(f.rest_spread_deg, g.rest_spread_deg) << k;
    EXPECT_EQ(f.arch_deg, g.arch_deg) << k;
  }
  for (int j = 0; j < solver::kNumJoints; ++j) {
    const auto& u = a.joints[j];
    const auto& v = b.joints[j];
    EXPECT_EQ(u.lower_deg, v.lower_deg) << solver::kJointNames[j];
    EXPECT_EQ(u.upper_deg, v.upper_deg) << solver::kJointNames[j];
    EXPECT_EQ(u.rest_deg, v.rest_deg) << solver::kJointNames[j];
    EXPECT_EQ(u.sigma_deg, v.sigma_deg) << solver::kJointNames[j];
    EXPECT_EQ(u.weight, v.weight) << solver::kJointNames[j];
  }
}

// The error's location, or fails.
SourceLocation ErrorWhere(const std::string& text) {
  try {
    ParseArmModelOptions(text, "test.toml", ".");
  } catch (const Error& e) {
    EXPECT_TRUE(e.where().has_value()) << e.what();
    if (e.where()) return *e.where();
    return {};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(ArmModelConfig, DefaultFileEqualsTheDocumentedDefaults) {
  ExpectSameOptions(LoadArmModelOptions(HandDir() / "default.toml"), ArmModelOptions{});
}

TEST(ArmModelConfig, SmallAndLargeHandsAreOneLineOverTheDefault) {
  const ArmModelOptions small = LoadArmModelOptions(HandDir() / "small.toml");
  ArmModelOptions expected;
  expected.hand_length_mm = 165.0;
  expected.stature_m = 1.60;
  ExpectSameOptions(small, expected);
  EXPECT_EQ(LoadArmModelOptions(HandDir() / "large.toml").hand_length_mm, 210.0);

  // The small hand's fingers are shorter by 165/190, its arm by 1.60/1.75.
  const solver::ArmModel s(small, solver::Side::kRight);
  const solver::ArmModel d(ArmModelOptions{}, solver::Side::kRight);
  const int pip = solver::FingerFirstJoint(3) + 2;
  EXPECT_NEAR(s.joint(pip).p_PJ.norm(), d.joint(pip).p_PJ.norm() * 165.0 / 190.0, 1e-12);
  EXPECT_NEAR(s.joint(solver::kElbowFlexion).p_PJ.norm(),
              d.joint(solver::kElbowFlexion).p_PJ.norm() * 1.60 / 1.75, 1e-12);
}

TEST(ArmModelConfig, MissingKeysKeepTheDefaults) {
  const ArmModelOptions o = ParseArmModelOptions(
      "hand_length_mm = 180\n[joints.elbow_flexion]\nrest_deg = 70.0\n", "t.toml", ".");
  ArmModelOptions expected;
  expected.hand_length_mm = 180.0;
  expected.joints[solver::kElbowFlexion].rest_deg = 70.0;
  ExpectSameOptions(o, expected);
  const ArmModelOptions identity =
      ParseArmModelOptions("prior_covariance = \"identity\"\n", "t.toml", ".");
  EXPECT_EQ(identity.prior_covariance, solver::PriorCovariance::kIdentity);
}

TEST(ArmModelConfig, UnknownKeysAreErrorsWithLineAndColumn) {
  SourceLocation w = ErrorWhere("hand_length_mm = 180\n  hand_lenght_mm = 170\n");
  EXPECT_EQ(w.file, "test.toml");
  EXPECT_EQ(w.line, 2);
  EXPECT_EQ(w.column, 3);
  w = ErrorWhere("[joints.elbow_flexion]\nlower_deg = 0\nmax_deg = 150\n");
  EXPECT_EQ(w.line, 3);
  w = ErrorWhere("[fingers.thumb]\nproximal_ratio = 0.2\n");
  EXPECT_EQ(w.line, 1);
  w = ErrorWhere("[joints]\nwrist_twist = { lower_deg = 0 }\n");
  EXPECT_EQ(w.line, 2);
  try {
    ParseArmModelOptions("[arm]\nupper_arm = 0.2\n", "hand.toml", ".");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("hand.toml:2:1: unknown key 'arm.upper_arm'", 0), 0u)
        << e.what();
  }
}

TEST(ArmModelConfig, WrongTypesAndBadValuesAreLocatedErrors) {
  EXPECT_EQ(ErrorWhere("stature_m = \"tall\"\n").line, 1);
  EXPECT_EQ(ErrorWhere("\narm = 3\n").line, 2);
  EXPECT_EQ(ErrorWhere("prior_covariance = \"wide\"\n").line, 1);
  EXPECT_EQ(ErrorWhere("# x\nhand_length_mm = -190\n").line, 2);
  // A joint whose rest pose lies outside its limits, located at its table.
  EXPECT_EQ(ErrorWhere("\n\n[joints.elbow_flexion]\nrest_deg = 170.0\n").line, 3);
  // TOML syntax errors keep toml++'s location.
  EXPECT_EQ(ErrorWhere("hand_length_mm = = 3\n").line, 1);
}

TEST(ArmModelConfig, MissingFilesAndBaseCyclesAreErrors) {
  EXPECT_THROW(LoadArmModelOptions(HandDir() / "no_such_hand.toml"), Error);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ph_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "loop.toml") << "base = \"loop.toml\"\n";
  EXPECT_THROW(LoadArmModelOptions(dir / "loop.toml"), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ph::config
