// Samples a Motion at a frame rate and scores it against the notes it should play.
#include "solver/motion_metrics.h"

#include <algorithm>
#include <cmath>

#include "solver/kinematics.h"

namespace ph::solver {
namespace {

struct PlayedNote {
  double onset_s, release_s;
  double window_start_s, window_end_s;  // "being played"
  double scored_until_s;                // release_s, earlier before a quick re-strike
  Side side;
};

Side SideOf(scores::Hand hand) {
  return hand == scores::Hand::kLeft ? Side::kLeft : Side::kRight;
}

// The latest key pose strictly before t (minus a merge margin), or t itself when none.
double PoseBefore(const ArmTrack& track, double t) {
  auto it = std::lower_bound(track.time_s.begin(), track.time_s.end(), t - 1e-4);
  return it == track.time_s.begin() ? t : *(it - 1);
}

// The deepest push of one arm's pads on one key at time t.
double ArmDepression(const Motion& motion, const ArmModel& model, const Key& key, double t,
                     ArmData* data) {
  ForwardKinematics(model, motion.Sample(model.side(), t), data);
  double d = 0;
  for (int f = 0; f < kNumFingers; ++f)
    d = std::max(d, KeyDepression(key, data->p_KP[f]));
  return d;
}

// Signed onset error of one note, or false when the key never gets pressed near the onset.
bool OnsetError(const Motion& motion, const ArmModel& model, const Key& key, double onset_s,
                double earliest_s, const MetricsOptions& o, ArmData* data, double* error_s) {
  constexpr double kStepS = 0.002;
  const double t0 = std::max(onset_s - o.onset_search_s, std::min(earliest_s, onset_s));
  const double t1 = onset_s + 0.5 * o.onset_search_s;
  const int steps = static_cast<int>(std::ceil((t1 - t0) / kStepS));
  std::vector<double> t;
  for (int i = 0; i <= steps; ++i)
    t.push_back(t0 + i * kStepS);
  // And the arm's key poses: there the pads are on their targets, and a struck key may be at its
  // bottom for less than a step around one (the grid stepped over D#5's strike and timed it at
  // the next hold pose, 13.9 ms late: Für Elise corpus, 66.58 s, method A, group b).
  const std::vector<double>& poses = motion.track(model.side()).time_s;
  t.insert(t.end(), std::upper_bound(poses.begin(), poses.end(), t0),
           std::lower_bound(poses.begin(), poses.end(), t1));
  std::sort(t.begin(), t.end());
  const int n = static_cast<int>(t.size()) - 1;
  std::vector<double> d(t.size());
  for (int i = 0; i <= n; ++i)
    d[i] = ArmDepression(motion, model, key, t[i], data);
  // A key still down from its previous note must come up before this note can strike it.
  int start = 0;
  while (start <= n && d[start] > o.false_fraction)
    ++start;
  if (start > n) start = 0;
  double peak = 0;
  for (int i = start; i <= n; ++i)
    peak = std::max(peak, d[i]);
  if (peak < o.pressed_fraction) return false;
  const double threshold = o.bottom_fraction * peak;
  int i = start;
  while (d[i] < threshold)
    ++i;
  double lo = i > 0 ? t[i - 1] : t[0], hi = t[i];
  if (i > start) {
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (ArmDepression(motion, model, key, mid, data) >= threshold ? hi : lo) = mid;
    }
  }
  *error_s = hi - onset_s;
  return true;
}

}  // namespace

MotionMetrics ComputeMotionMetrics(const Motion& motion, const std::vector<scores::Note>& notes,
                                   const ArmModel& left, const ArmModel& right,
                                   const Keyboard& keyboard, const MetricsOptions& options) {
  MotionMetrics m;
  const MetricsOptions& o = options;
  std::array<std::vector<PlayedNote>, kNumKeys> by_key;
  ArmData data;

  // Per key, its notes with their "being played" windows.
  for (const scores::Note& n : notes) {
    if (!Keyboard::HasKey(n.pitch)) continue;
    const Side side = SideOf(n.hand);
    by_key[n.pitch - kLowestPitch].push_back(
        {n.onset_s, n.release_s,
         std::min(PoseBefore(motion.track(side), n.onset_s), n.onset_s - o.approach_window_s),
         n.release_s + o.release_window_s, n.release_s, side});
  }
  for (auto& list : by_key) {
    std::sort(list.begin(), list.end(),
              [](const PlayedNote& a, const PlayedNote& b) { return a.onset_s < b.onset_s; });
    for (std::size_t i = 0; i + 1 < list.size(); ++i)
      if (list[i + 1].onset_s - list[i].release_s < o.repeat_window_s)
        list[i].scored_until_s = std::max(list[i].onset_s, list[i].release_s - o.repeat_window_s);
  }

  // Per note: the onset error, searched after the key's previous note.
  double error_sum = 0;
  for (int key = 0; key < kNumKeys; ++key) {
    const std::vector<PlayedNote>& list = by_key[key];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ArmModel& model = list[i].side == Side::kLeft ? left : right;
      const double earliest = i == 0 ? -INFINITY : list[i - 1].scored_until_s;
      double error = 0;
      if (OnsetError(motion, model, keyboard.key(key + kLowestPitch), list[i].onset_s, earliest, o,
                     &data, &error)) {
        m.onset_errors.push_back({key + kLowestPitch, list[i].onset_s, error});
        error_sum += std::abs(error);
        m.max_abs_onset_error_s = std::max(m.max_abs_onset_error_s, std::abs(error));
      } else {
        ++m.missed_notes;
      }
    }
  }
  if (!m.onset_errors.empty())
    m.mean_abs_onset_error_s = error_sum / static_cast<double>(m.onset_errors.size());

  // Frame by frame: presses, false presses, limits, prior, pads for the differences.
  const double dt = 1.0 / o.fps;
  const int frames = static_cast<int>(std::floor((motion.end_s() - motion.start_s()) * o.fps)) + 1;
  m.frames = frames;
  std::array<std::size_t, kNumKeys> first{};
  std::array<Eigen::Vector3d, 2 * kNumFingers> pads;
  std::vector<std::array<Eigen::Vector3d, 2 * kNumFingers>> history;  // last four frames
  double energy_sum = 0, jerk_sum = 0;
  long jerk_count = 0;
  std::array<JointVector, 2> previous_q;
  for (int k = 0; k < frames; ++k) {
    const double t = motion.start_s() + k * dt;
    for (int s = 0; s < 2; ++s) {
      const ArmModel& model = s == 0 ? left : right;
      const JointVector q = motion.Sample(model.side(), t);
      const JointVector q_before = k > 0 ? previous_q[s] : q;
      if (k > 0) {
        int joint = 0;
        const double speed =
            (q - previous_q[s]).head<kWristDeviation + 1>().cwiseAbs().maxCoeff(&joint) * o.fps;
        if (speed > m.peak_arm_speed_rad_s) {
          m.peak_arm_speed_rad_s = speed;
          m.peak_arm_side = model.side();
          m.peak_arm_joint = joint;
          m.peak_arm_time_s = t;
        }
        m.arm_snaps += speed > o.arm_snap_rad_s;
      }
      previous_q[s] = q;
      for (int j = 0; j < kNumJoints; ++j) {
        m.limit_violations += q(j) < model.lower()(j) - 1e-9 || q(j) > model.upper()(j) + 1e-9;
        m.on_limit[s][j].lower += q(j) <= model.lower()(j) + o.on_limit_rad;
        m.on_limit[s][j].upper += q(j) >= model.upper()(j) - o.on_limit_rad;
      }
      const double e = model.PriorEnergy(q);
      energy_sum += e;
      m.max_prior_energy = std::max(m.max_prior_energy, e);
      ForwardKinematics(model, q, &data);
      for (int f = 0; f < kNumFingers; ++f) {
        pads[s * kNumFingers + f] = data.p_KP[f];
        if (history.empty()) continue;
        const double moved = (data.p_KP[f] - history.back()[s * kNumFingers + f]).norm();
        const double turn =
            (q - q_before).segment<4>(FingerFirstJoint(f + 1)).cwiseAbs().maxCoeff() * o.fps;
        m.finger_flips += moved < o.still_pad_m && turn > o.finger_flip_rad_s;
      }
    }
    const std::array<double, kNumKeys> depression = KeyDepressions(keyboard, pads);
    for (int key = 0; key < kNumKeys; ++key) {
      const std::vector<PlayedNote>& list = by_key[key];
      while (first[key] < list.size() && list[first[key]].window_end_s < t - 1.0)
        ++first[key];
      bool truth = false, ignore = false, playing = false;
      for (std::size_t i = first[key]; i < list.size() && list[i].window_start_s <= t + 1.0; ++i) {
        const PlayedNote& n = list[i];
        truth |= n.onset_s <= t && t < n.release_s;
        ignore |= std::abs(t - n.onset_s) < o.transition_tolerance_s ||
                  std::abs(t - n.release_s) < o.transition_tolerance_s ||
                  (t >= n.scored_until_s && t < n.release_s);
        playing |= n.window_start_s <= t && t <= n.window_end_s;
      }
      const double d = depression[key];
      if (!playing && d > o.false_fraction) {
        ++m.false_presses;
        m.max_false_depression = std::max(m.max_false_depression, d);
      }
      if (ignore) continue;
      const bool pressed = d >= o.pressed_fraction;
      m.true_positives += pressed && truth;
      m.false_positives += pressed && !truth;
      m.false_negatives += !pressed && truth;
    }
    // Fingertip speed and jerk (third backward difference).
    history.push_back(pads);
    if (history.size() > 4) history.erase(history.begin());
    const std::size_t h = history.size();
    for (int p = 0; p < 2 * kNumFingers; ++p) {
      if (h >= 2)
        m.peak_fingertip_speed_mps = std::max(
            m.peak_fingertip_speed_mps, (history[h - 1][p] - history[h - 2][p]).norm() * o.fps);
      if (h == 4) {
        const Eigen::Vector3d jerk =
            (history[3][p] - 3 * history[2][p] + 3 * history[1][p] - history[0][p]) *
            (o.fps * o.fps * o.fps);
        jerk_sum += jerk.squaredNorm();
        ++jerk_count;
      }
    }
  }
  m.mean_prior_energy = energy_sum / (2.0 * frames);
  if (jerk_count > 0) m.mean_squared_jerk = jerk_sum / static_cast<double>(jerk_count);
  const long tp = m.true_positives;
  m.precision = tp + m.false_positives > 0 ? double(tp) / double(tp + m.false_positives) : 1.0;
  m.recall = tp + m.false_negatives > 0 ? double(tp) / double(tp + m.false_negatives) : 1.0;
  m.f1 = m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : 0.0;

  // Key poses.
  double residual_sum = 0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const ArmTrack& track = motion.track(side);
    for (std::size_t i = 0; i < track.time_s.size(); ++i) {
      ++m.key_poses;
      m.unreachable_poses += track.status[i] == IkStatus::kUnreachable;
      residual_sum += track.residual_m[i];
      m.max_ik_residual_m = std::max(m.max_ik_residual_m, track.residual_m[i]);
    }
  }
  m.mean_ik_residual_m = residual_sum / m.key_poses;
  return m;
}

}  // namespace ph::solver
