// Turns a Motion at time t (or over a shutter interval) into a raytrace::Scene: both arms posed
// by forward kinematics and skinned, the keys turned by their depression, the studio and the
// camera presets.
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/render.h"
#include "raytrace/scene.h"
#include "scene/body_mesh.h"
#include "scene/key_contact.h"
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
  // Skin up to this deep inside a key that is not down is pushed out to the key's nearest face
  // (scene/key_contact.h), m; 0: off. Skin gives that much against a hard edge: a fingertip's
  // pulp flattens by 2–3 mm under a key's force, and the soft tissue over a finger's sides is
  // 2–4 mm thick. Deeper skin is left in the key, where it shows as the pose error it is.
  double key_contact_m = 0.002;
};

// What one arm looks like at a time: its joint angles, the skinned skin and sleeve vertices in
// W (m) and its fingertip pads in K (m), for tests and exporters.
struct ArmFrame {
  solver::JointVector q;
  std::vector<raytrace::Vec3> skin_positions, skin_normals;
  std::vector<raytrace::Vec3> sleeve_positions, sleeve_normals;
  std::array<Eigen::Vector3d, solver::kNumFingers> pads_K;
  // Skin vertices pushed out of the keys they grazed (FrameBuilderOptions::key_contact_m).
  int contact_vertices = 0;
};

// The interval a frame is exposed over and how many poses sample it: `steps` times evenly spaced
// from open_s to close_s (s), which the renderer's ray time 0..1 spans (raytrace::Scene's
// multi-step UpdateMesh and SetInstanceTransform). One step: the frame's time only, no blur.
struct FrameShutter {
  double open_s = 0, close_s = 0;
  int steps = 1;                 // 1, or 2 to 129
  double StepTime(int k) const;  // s, k in [0, steps)
};

// The shutter of the frame shown at t_s of a movie at `fps`: shutter.angle_deg / 360 of the
// frame interval, centred on t_s or opening at it, sampled at `steps` poses. One step at t_s
// when the shutter is not enabled or steps < 2. Render with the same ShutterOptions.
FrameShutter MakeFrameShutter(const raytrace::ShutterOptions& shutter, double t_s, double fps,
                              int steps);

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
  // The frame shown at t_s, exposed over `shutter`: skin, sleeves, nails and keys posed at each
  // step and handed to the renderer as multi-step geometry; what does not move over the
  // interval (and the static scene) stays single-step. One step is Build(t_s), bit for bit.
  // Throws ph::Error on a bad shutter (steps outside 1..129, close before open, not finite).
  const raytrace::Scene& Build(double t_s, const FrameShutter& shutter);
  // The last Build's arms at its frame time t_s (index 0 the left, 1 the right) and key
  // depressions (0..1, index pitch − 21).
  const ArmFrame& arm(solver::Side side) const { return arms_[Index(side)].frame; }
  const std::array<double, solver::kNumKeys>& key_depressions() const { return depressions_; }
  // The same at each of the last Build's shutter steps (one entry when it was not blurred).
  const std::vector<ArmFrame>& arm_steps(solver::Side side) const {
    return arms_[Index(side)].steps;
  }
  const std::vector<std::array<double, solver::kNumKeys>>& key_depression_steps() const {
    return depression_steps_;
  }
  // The times (s) those steps were posed at: shutter.StepTime(k), except that a step within a
  // nanosecond of t_s is posed at t_s exactly.
  const std::vector<double>& step_times() const { return step_times_; }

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
    std::vector<ArmFrame> steps;
    // X_WN of each nail at each step: the distal bone's skinning transform in W.
    std::vector<std::array<raytrace::Transform, solver::kNumFingers>> nail_steps;
  };
  using NailTransforms = std::array<raytrace::Transform, solver::kNumFingers>;
  static int Index(solver::Side side) { return side == solver::Side::kLeft ? 0 : 1; }
  void AddArm(const solver::ArmModel& model, Arm* arm);
  // Poses one arm at t (s): joints, skinned skin and sleeve (K), pads and nail transforms.
  void PoseArm(double t_s, solver::Side side, const Arm& arm, ArmFrame* frame,
               NailTransforms* nails) const;
  // Hands an arm's steps to the scene: single-step when it does not move over them.
  void UploadArm(Arm* arm);
  void TurnKeys();
  void FindPlayedRange();

  const solver::Motion& motion_;
  const solver::Keyboard& keyboard_;
  FrameBuilderOptions options_;
  std::unique_ptr<raytrace::Scene> scene_;
  std::unique_ptr<Piano> piano_;
  KeyContact key_contact_;
  std::array<Arm, 2> arms_;
  std::array<double, solver::kNumKeys> depressions_{};
  std::vector<std::array<double, solver::kNumKeys>> depression_steps_;
  std::vector<double> step_times_;  // s, of the last Build
  // Per arm (left, right): the lowest and highest pitch its fingertips reach.
  std::array<std::array<int, 2>, 2> range_{};
};

// X_WK · X for a rigid transform X in K, as the renderer's single-precision Transform.
raytrace::Transform ToTransform(const Eigen::Isometry3d& X);

}  // namespace ph::scene
