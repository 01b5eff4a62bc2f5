// Interpolates key poses (linear, as the paper, or monotone cubic Hermite) and derives the keys'
// depression from the fingertip pads.
#include "solver/motion.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/error.h"

namespace ph::solver {

std::string ToString(Interpolation interpolation) {
  return interpolation == Interpolation::kLinear ? "linear" : "smooth";
}

Interpolation ParseInterpolation(const std::string& name) {
  if (name == "linear") return Interpolation::kLinear;
  if (name == "smooth") return Interpolation::kSmooth;
  throw Error("unknown interpolation '" + name + "'; use linear or smooth");
}

Motion::Motion(ArmTrack left, ArmTrack right, Interpolation interpolation)
    : left_(std::move(left)), right_(std::move(right)), interpolation_(interpolation) {
  for (const ArmTrack* t : {&left_, &right_}) {
    PH_CHECK(!t->time_s.empty());
    PH_CHECK(t->q.size() == t->time_s.size());
    PH_CHECK(t->residual_m.size() == t->time_s.size());
    PH_CHECK(t->status.size() == t->time_s.size());
    for (std::size_t i = 1; i < t->time_s.size(); ++i)
      PH_CHECK(t->time_s[i] > t->time_s[i - 1]);
  }
  ComputeTangents(left_, &left_tangents_);
  ComputeTangents(right_, &right_tangents_);
}

// Fritsch–Carlson: the harmonic mean of neighbouring slopes, zero at extrema, so each joint
// stays between its key values and every key pose is met exactly.
void Motion::ComputeTangents(ArmTrack& track, std::vector<JointVector>* tangents) const {
  const std::size_t n = track.time_s.size();
  tangents->assign(n, JointVector::Zero());
  if (interpolation_ != Interpolation::kSmooth || n < 3) return;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = track.time_s[i] - track.time_s[i - 1];
    const double h1 = track.time_s[i + 1] - track.time_s[i];
    for (int j = 0; j < kNumJoints; ++j) {
      const double s0 = (track.q[i](j) - track.q[i - 1](j)) / h0;
      const double s1 = (track.q[i + 1](j) - track.q[i](j)) / h1;
      if (s0 * s1 <= 0) continue;
      // Weighted harmonic mean for unequal intervals (Fritsch & Butland 1984).
      const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
      (*tangents)[i](j) = (w0 + w1) / (w0 / s0 + w1 / s1);
    }
  }
}

JointVector Motion::Sample(Side side, double t) const {
  const ArmTrack& track = this->track(side);
  const std::vector<JointVector>& m = side == Side::kLeft ? left_tangents_ : right_tangents_;
  const std::vector<double>& ts = track.time_s;
  if (!(t > ts.front())) return track.q.front();
  if (t >= ts.back()) return track.q.back();
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()) - 1;
  const double h = ts[i + 1] - ts[i];
  const double s = (t - ts[i]) / h;
  if (interpolation_ == Interpolation::kLinear) return (1 - s) * track.q[i] + s * track.q[i + 1];
  // Cubic Hermite basis.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * track.q[i] + h10 * h * m[i] + h01 * track.q[i + 1] + h11 * h * m[i + 1];
}

double Motion::start_s() const {
  return std::min(left_.time_s.front(), right_.time_s.front());
}

double Motion::end_s() const {
  return std::max(left_.time_s.back(), right_.time_s.back());
}

double KeyDepression(const Key& key, const Eigen::Vector3d& p_K) {
  if (p_K.y() >= key.top_y || !key.ContainsTop(p_K.x(), p_K.z())) return 0.0;
  // The angle below the rest top, seen from the hinge (Keyboard::PressedPoint's rotation).
  const double dy = key.pivot_K.y() - p_K.y();
  const double dz = p_K.z() - key.pivot_K.z();
  if (dz <= 0) return 0.0;
  const double angle = std::atan2(dy, dz);
  return std::clamp(angle / key.max_angle_rad, 0.0, 1.0);
}

std::array<double, kNumKeys> KeyDepressions(const Keyboard& keyboard,
                                            std::span<const Eigen::Vector3d> pads) {
  std::array<double, kNumKeys> depression{};
  const double w = keyboard.options().white_pitch_m;
  for (const Eigen::Vector3d& p : pads) {
    if (p.y() >= keyboard.options().black_height_m) continue;
    // Only keys near the pad's white slot can contain it.
    const double x_lo = p.x() - 2 * w, x_hi = p.x() + 2 * w;
    for (const Key& key : keyboard.keys()) {
      if (key.centre_x < x_lo || key.centre_x > x_hi) continue;
      double& d = depression[key.pitch - kLowestPitch];
      d = std::max(d, KeyDepression(key, p));
    }
  }
  return depression;
}

}  // namespace ph::solver
