// Skin against the keys it touches but does not play: the soft tissue gives where it meets a
// key's hard body, as a fingertip's side flattens against the wall of the key beside its own.
#pragma once

#include <array>
#include <vector>

#include "raytrace/vec.h"
#include "solver/keyboard.h"

namespace ph::scene {

class KeyContact {
 public:
  // The keyboard must outlive this.
  explicit KeyContact(const solver::Keyboard& keyboard);

  // Moves each point (K, m) that is inside a key at rest (depression 0, index pitch − 21) by at
  // most max_depth_m, to just outside the face nearest to it: the top, a side wall or the front.
  // A key is the prism of its top face (Key::ContainsTop) from bottom_y to top_y. Points deeper
  // than max_depth_m, and points in a key that is down at all, are left where they are: the
  // first are a pose the solver got wrong, not skin giving, and the second a key being played.
  // Returns how many points moved.
  int Resolve(const std::array<double, solver::kNumKeys>& depressions, double max_depth_m,
              std::vector<raytrace::Vec3>* points) const;

 private:
  const solver::Keyboard& keyboard_;
  // By white slot (x in [i·W, (i+1)·W)): the keys whose top face overlaps it, index pitch − 21.
  std::vector<std::vector<int>> keys_by_slot_;
  std::array<std::vector<Eigen::Vector2d>, solver::kNumKeys> outlines_;  // Key::Outline()
  float top_y_ = 0, bottom_y_ = 0, back_z_ = 0;                          // of all the keys together
};

}  // namespace ph::scene
