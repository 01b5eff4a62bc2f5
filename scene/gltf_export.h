// Binary glTF 2.0 export of a Motion: both arms' skeletons animated by their joint angles, the
// skinned meshes, the keys turned by their depression and the camera presets, for animators.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/vec.h"
#include "solver/arm_model.h"
#include "solver/keyboard.h"
#include "solver/motion.h"

namespace ph::scene {

// A metallic-roughness material; base_color is linear RGBA, 0..1.
struct GltfMaterial {
  std::string name = "default";
  std::array<double, 4> base_color = {0.8, 0.8, 0.8, 1.0};
  double metallic = 0.0;
  double roughness = 0.5;
};

// A triangle mesh in frame K at the rest pose (scene/skeleton.h RestPose for an arm's meshes,
// the keys up), m. Normals unit, one per position; three indices a triangle.
struct GltfMesh {
  std::string name;
  std::vector<raytrace::Vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  // A skinned mesh: per vertex up to four bones (scene/skeleton.h numbering: 0..26 the joint
  // frames, 27 the shoulder base) and their weights (summing to 1). Both empty for a rigid mesh.
  std::vector<std::array<int, 4>> bones;
  std::vector<std::array<float, 4>> weights;
  // A rigid mesh of an arm moves with this bone (a nail on its distal phalanx).
  int rigid_bone = -1;
  GltfMaterial material;
};

// A camera preset, in K (= W): the glTF camera looks along −z of its node with y up.
struct GltfCamera {
  std::string name;
  raytrace::CameraParams params;
};

// What the file holds beyond the skeletons, which come from the arm models.
struct GltfContent {
  std::array<std::vector<GltfMesh>, 2> arm_meshes;  // index 0 the left arm, 1 the right
  // One mesh per key (index pitch − 21) in K at rest; empty: a box per key from its outline.
  std::vector<GltfMesh> key_meshes;
  GltfMaterial white_key = {"ivory", {0.80, 0.78, 0.72, 1.0}, 0.0, 0.25};
  GltfMaterial black_key = {"ebony", {0.02, 0.02, 0.02, 1.0}, 0.0, 0.2};
  std::vector<GltfCamera> cameras;
};

struct GltfExportOptions {
  double fps = 30;             // animation samples per second, > 0
  double aspect = 16.0 / 9.0;  // the cameras' width / height, > 0
  double camera_zfar_m = 100;  // far clip plane of the cameras
  double camera_znear_m = 0.01;
};

// Node names: "L_" / "R_" + kJointNames[j] for the joint frames ("R_elbow_flexion"), + "base"
// for the shoulder base B (the arm's root), + "<finger>_pad" for the fingertip pads p_KF1..p_KF5
// (thumb..little: children of the distal joints, ArmModel::point); "key_<pitch>" for the keys.
std::string JointNodeName(solver::Side side, int joint);
std::string BaseNodeName(solver::Side side);
std::string PadNodeName(solver::Side side, int finger);
std::string KeyNodeName(int pitch);

// The sample times of the animation: t_k = motion.start_s() + k / fps, k = 0 .. count − 1 with
// count = floor((end − start) · fps) + 1 (the frames of `pianohands motion`); the file's times
// are t_k − start_s, s.
std::vector<double> SampleTimes(const solver::Motion& motion, double fps);

// The .glb bytes of the motion. Throws ph::Error on bad options or meshes (wrong sizes, bones
// out of range, non-finite values).
std::string EncodeGlb(const solver::Motion& motion, const solver::ArmModel& left,
                      const solver::ArmModel& right, const solver::Keyboard& keyboard,
                      const GltfContent& content, const GltfExportOptions& options = {});

// EncodeGlb written atomically to `path` (core/atomic_file.h).
void WriteGlb(const std::filesystem::path& path, const solver::Motion& motion,
              const solver::ArmModel& left, const solver::ArmModel& right,
              const solver::Keyboard& keyboard, const GltfContent& content,
              const GltfExportOptions& options = {});

}  // namespace ph::scene
