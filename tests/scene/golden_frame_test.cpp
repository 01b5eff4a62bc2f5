// Golden frames of the whole scene: a chord held on the keyboard, from the overhead and the
// close-up cameras, small and at few samples (references in tests/scene/golden/).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "raytrace/render.h"
#include "scene/frame_builder.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/motion_builder.h"
#include "tests/golden_image.h"
#include "tests/test_util.h"

namespace ph::scene {
namespace {

class GoldenFrame : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    performance_ = new scores::Performance(scores::ReadPerformance(
        (ph::testing::SourceDir() / "scores/library/chord_progression.musicxml").string()));
    solver::AssignFingering(*performance_);
    solver::MotionOptions options;
    options.key_poses.ik.method = solver::IkMethod::kPrior;
    // As `pianohands render` makes it (MotionConfig::clearance).
    options.key_poses.hand_clearance = true;
    options.key_poses.finger_shape = true;
    built_ = new solver::BuiltMotion(
        solver::BuildMotion(*performance_, left_, right_, solver::DefaultKeyboard(), options));
    const FrameBuilderOptions frame_options;
    builder_ =
        new FrameBuilder(built_->motion, left_, right_, solver::DefaultKeyboard(), frame_options);
  }
  static void TearDownTestSuite() {
    delete builder_;
    delete built_;
    delete performance_;
  }

  // The first chord (C major, both hands) is held from 0 to 4 s of the piece.
  static void Check(const std::string& preset) {
    const raytrace::Scene& scene = builder_->Build(1.0);
    raytrace::RenderOptions o;
    o.width = 128;
    o.height = 72;
    o.spp = 16;
    o.seed = 7;
    const raytrace::Camera camera(builder_->Camera(preset, double(o.width) / o.height), o.width,
                                  o.height);
    raytrace::RenderStats stats;
    const raytrace::Film film = raytrace::Render(scene, camera, o, &stats);
    EXPECT_EQ(stats.non_finite, 0u);
    ph::testing::ExpectMatchesGolden(
        ph::testing::SourceDir() / "tests/scene/golden" / ("chord_" + preset + ".exr"), o.width,
        o.height, film.beauty);
  }

  static inline const solver::ArmModel left_{solver::ArmModelOptions{}, solver::Side::kLeft};
  static inline const solver::ArmModel right_{solver::ArmModelOptions{}, solver::Side::kRight};
  static inline scores::Performance* performance_ = nullptr;
  static inline solver::BuiltMotion* built_ = nullptr;
  static inline FrameBuilder* builder_ = nullptr;
};

TEST_F(GoldenFrame, ChordOverhead) {
  Check("overhead");
}
TEST_F(GoldenFrame, ChordCloseupRight) {
  Check("closeup-right");
}

}  // namespace
}  // namespace ph::scene
