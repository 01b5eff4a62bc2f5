// Pushes skin out of the keys it grazes (scene/key_contact.h).
#include "scene/key_contact.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ph::scene {
namespace {

// How far past the face a moved point lands, m: outside the key for every test's tolerance and
// far below what the eye sees.
constexpr double kBeyond = 1e-5;

struct Exit {
  double depth = INFINITY;  // m to the nearest face
  Eigen::Vector3d to;       // the point just outside it
};

// The nearest way out of `key` for p, which is inside its top-face prism (not through the
// bottom: skin never comes from below); `outline` is the key's Key::Outline().
Exit NearestExit(const solver::Key& key, const std::vector<Eigen::Vector2d>& outline,
                 const Eigen::Vector3d& p) {
  Exit best;
  best.depth = key.top_y - p.y();
  best.to = {p.x(), key.top_y + kBeyond, p.z()};
  auto consider = [&](const Eigen::Vector2d& q) {
    const Eigen::Vector2d d = q - Eigen::Vector2d(p.x(), p.z());
    const double depth = d.norm();
    if (depth >= best.depth || depth <= 0) return;
    const Eigen::Vector2d out = q + d / depth * kBeyond;
    best.depth = depth;
    best.to = {out.x(), p.y(), out.y()};
  };
  if (key.black) {
    const double half = 0.5 * key.top_width;
    consider({key.centre_x - half, p.z()});
    consider({key.centre_x + half, p.z()});
    consider({p.x(), key.front_z});
    consider({p.x(), key.back_z});
    return best;
  }
  // A white key's outline is one polygon (the notches included): its nearest edge point.
  const Eigen::Vector2d xz(p.x(), p.z());
  for (size_t e = 0; e < outline.size(); ++e) {
    const Eigen::Vector2d a = outline[e], b = outline[(e + 1) % outline.size()];
    const double t = std::clamp((xz - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    consider(a + t * (b - a));
  }
  return best;
}

bool Inside(const solver::Key& key, const Eigen::Vector3d& p) {
  return p.y() < key.top_y && p.y() > key.bottom_y && key.ContainsTop(p.x(), p.z());
}

}  // namespace

KeyContact::KeyContact(const solver::Keyboard& keyboard) : keyboard_(keyboard) {
  const double w = keyboard.options().white_pitch_m;
  int slots = 0;
  top_y_ = -INFINITY;
  bottom_y_ = INFINITY;
  back_z_ = INFINITY;
  for (const solver::Key& key : keyboard.keys()) {
    if (!key.black) slots = std::max(slots, key.white_index + 1);
    top_y_ = std::max(top_y_, static_cast<float>(key.top_y));
    bottom_y_ = std::min(bottom_y_, static_cast<float>(key.bottom_y));
    back_z_ = std::min(back_z_, static_cast<float>(key.back_z));
  }
  keys_by_slot_.resize(slots);
  for (int i = 0; i < solver::kNumKeys; ++i) {
    const solver::Key& key = keyboard.keys()[i];
    outlines_[i] = key.Outline();
    const double x0 = std::min(key.front_x_min, key.back_x_min);
    const double x1 = std::max(key.front_x_max, key.back_x_max);
    const int s0 = std::max(0, static_cast<int>(std::floor(x0 / w)));
    const int s1 = std::min(slots - 1, static_cast<int>(std::floor(x1 / w)));
    for (int s = s0; s <= s1; ++s)
      keys_by_slot_[s].push_back(i);
  }
}

int KeyContact::Resolve(const std::array<double, solver::kNumKeys>& depressions, double max_depth_m,
                        std::vector<raytrace::Vec3>* points) const {
  PH_CHECK(max_depth_m >= 0);
  if (max_depth_m == 0) return 0;
  const double w = keyboard_.options().white_pitch_m;
  const int slots = static_cast<int>(keys_by_slot_.size());
  int moved = 0;
  for (raytrace::Vec3& v : *points) {
    // Most of the skin is above the keys or in front of them.
    if (v.y >= top_y_ || v.y <= bottom_y_ || v.z > 0 || v.z < back_z_) continue;
    Eigen::Vector3d p(v.x, v.y, v.z);
    bool changed = false;
    // A point pushed out of one key lands in the gap beside it or above it, outside every
    // other key; the second pass only confirms that.
    for (int pass = 0; pass < 2; ++pass) {
      const int slot = static_cast<int>(std::floor(p.x() / w));
      if (slot < 0 || slot >= slots) break;
      bool inside_any = false;
      for (const int k : keys_by_slot_[slot]) {
        const solver::Key& key = keyboard_.keys()[k];
        if (depressions[k] != 0 || !Inside(key, p)) continue;
        inside_any = true;
        const Exit exit = NearestExit(key, outlines_[k], p);
        if (exit.depth > max_depth_m) continue;
        p = exit.to;
        changed = true;
      }
      if (!inside_any || !changed) break;
    }
    if (changed) {
      v = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      ++moved;
    }
  }
  return moved;
}

}  // namespace ph::scene
