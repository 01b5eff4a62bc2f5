// The piano in the scene: 88 key instances that turn about their hinges, and the case around
// them (key bed, key slip, cheek blocks, felt, name board, fallboard, a grand's rim, plate with
// its strings, tuning pins, dampers and bridge, lid on its prop stick, music desk and legs), from
// the same solver::Keyboard layout the motion planner uses.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "raytrace/scene.h"
#include "scene/look.h"
#include "solver/keyboard.h"

namespace ph::scene {

class Piano {
 public:
  // Adds the piano to `scene` with frame K placed in W by X_WK: one prototype a distinct key
  // shape (keys of one shape share it), one instance a key (88), the case as static meshes,
  // and the materials of options. Keys start at rest.
  Piano(const solver::Keyboard& keyboard, const PianoOptions& options,
        const raytrace::Transform& X_WK, raytrace::Scene* scene);

  // Turns every key about its hinge (Key::pivot_K, axis +x) by its depression: a fraction
  // 0..1 of its travel (clamped), index pitch − 21. Sets instance transforms: call before
  // Scene::Commit.
  void SetKeyDepressions(const std::array<double, solver::kNumKeys>& depression);

  // X_WM of key `pitch` at `depression` (0..1, clamped): the prototype's frame M, which is K
  // shifted by anchor_x(pitch) along x at rest, turned about the hinge. A point of the top
  // moves as solver::Keyboard::PressedPoint says: the front edge drops by dip_m when fully down.
  raytrace::Transform KeyTransform(int pitch, double depression) const;

  // x (in K, m) of the prototype frame's origin of a key: where its mesh is anchored.
  double anchor_x(int pitch) const;
  int num_prototypes() const { return static_cast<int>(prototype_meshes_.size()); }
  int num_instances() const { return solver::kNumKeys; }
  // The prototype mesh key `pitch` instances, in frame M (m).
  const raytrace::TriangleMesh& KeyMesh(int pitch) const;
  // The case's static meshes, in W (m), as added to the scene.
  const std::vector<raytrace::TriangleMesh>& case_meshes() const { return case_meshes_; }
  int instance(int pitch) const;

 private:
  void AddKeys();
  void AddCase();
  // The grand's rim, plate, lid on its prop stick, music desk and legs behind z_front (K, m),
  // the spine's outside at x_spine, full_width wide at the front, the desk centred on x_centre.
  void AddGrandBody(double z_front, double x_spine, double full_width, double x_centre);
  // The strings of the 88 keys over the plate's top at y_plate, bass at x0 to treble at x1 (K,
  // m), from their tuning pins back to where string_end(x) (m behind z_front) says, with the
  // dampers and the bridge; a few meshes, one a material.
  void AddStrings(double z_front, double x0, double x1, double y_plate,
                  const std::function<double(double)>& string_end);

  solver::Keyboard keyboard_;
  PianoOptions options_;
  raytrace::Transform X_WK_;
  raytrace::Scene* scene_;
  int ivory_ = 0, ebony_ = 0, lacquer_ = 0, felt_ = 0, key_bed_ = 0, plate_ = 0, steel_ = 0,
      copper_ = 0, damper_ = 0;
  std::vector<raytrace::TriangleMesh> prototype_meshes_;
  std::vector<int> prototype_ids_;  // scene mesh ids of prototype_meshes_
  std::array<int, solver::kNumKeys> prototype_of_{};
  std::array<int, solver::kNumKeys> instance_{};
  std::array<double, solver::kNumKeys> anchor_x_{};
  std::vector<raytrace::TriangleMesh> case_meshes_;
};

}  // namespace ph::scene
