// Turns a Motion at time t into a raytrace::Scene: both arms posed by forward kinematics and
// skinned, the keys turned by their depression, the studio and the camera presets.
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/scene.h"
#include "scene/body_mesh.h"
#include "scene/look.h"
#include "scene/piano.h"
#include "scene/skinning.h"
#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/motion.h"

namespace ph::scene {

struct FrameBuilderOptions {
  SceneOptions look;  // piano, studio, cameras and the body materials (config/scene/*.toml)
  BodyMeshOptions mesh;
  SkinWeightOptions weights;
  SkinningMethod skinning = SkinningMethod::kDualQuaternion;
  raytrace::Transform X_WK;  // where the keyboard frame K sits in the world W (identity)
};

// What one arm looks like at a time: its joint angles, the skinned skin and sleeve vertices in
// W (m) and its fingertip pads in K (m), for tests and exporters.
struct ArmFrame {
  solver::JointVector q;
  std::vector<raytrace::Vec3> skin_positions, skin_normals;
  std::vector<raytrace::Vec3> sleeve_positions, sleeve_normals;
  std::array<Eigen::Vector3d, solver::kNumFingers> pads_K;
};

class FrameBuilder {
 public:
  // Builds the rest meshes and skin weights of both arms and the static scene once. The motion,
  // models and keyboard must outlive the builder. Throws ph::Error on bad options.
  FrameBuilder(const solver::Motion& motion, const solver::ArmModel& left,
               const solver::ArmModel& right, const solver::Keyboard& keyboard,
               const FrameBuilderOptions& options);
  ~FrameBuilder();

  // Poses both arms and the keys at t (s), refits what moved and commits the scene.
  const raytrace::Scene& Build(double t_s);
  // The last Build's arms (index 0 the left, 1 the right) and key depressions (0..1).
  const ArmFrame& arm(solver::Side side) const { return arms_[Index(side)].frame; }
  const std::array<double, solver::kNumKeys>& key_depressions() const { return depressions_; }

  // The camera of a preset ("overhead", "player", "side", "closeup-right") framing the keys the
  // motion plays, for an image of aspect width / height.
  raytrace::CameraParams Camera(const std::string& preset, double aspect) const;
  // The lowest and highest pitch any fingertip reaches over the key poses of the motion (of
  // both arms, or of one).
  int lowest_pitch() const { return std::min(range_[0][0], range_[1][0]); }
  int highest_pitch() const { return std::max(range_[0][1], range_[1][1]); }
  const std::array<int, 2>& played_range(solver::Side side) const { return range_[Index(side)]; }
  const ArmMeshes& meshes(solver::Side side) const { return arms_[Index(side)].meshes; }
  const SkinWeights& skin_weights(solver::Side side) const { return arms_[Index(side)].weights; }

 private:
  struct Arm {
    const solver::ArmModel* model = nullptr;
    ArmMeshes meshes;
    SkinWeights weights;
    std::unique_ptr<Skinner> skin, sleeve;
    BonePoses rest;
    int skin_mesh = -1, sleeve_mesh = -1;
    std::array<int, solver::kNumFingers> nail_instances{};
    ArmFrame frame;
  };
  static int Index(solver::Side side) { return side == solver::Side::kLeft ? 0 : 1; }
  void AddArm(const solver::ArmModel& model, Arm* arm);
  void PoseArm(double t_s, solver::Side side, Arm* arm);
  void FindPlayedRange();

  const solver::Motion& motion_;
  const solver::Keyboard& keyboard_;
  FrameBuilderOptions options_;
  std::unique_ptr<raytrace::Scene> scene_;
  std::unique_ptr<Piano> piano_;
  std::array<Arm, 2> arms_;
  std::array<double, solver::kNumKeys> depressions_{};
  // Per arm (left, right): the lowest and highest pitch its fingertips reach.
  std::array<std::array<int, 2>, 2> range_{};
};

// X_WK · X for a rigid transform X in K, as the renderer's single-precision Transform.
raytrace::Transform ToTransform(const Eigen::Isometry3d& X);

}  // namespace ph::scene
