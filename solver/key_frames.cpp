// Plans the pre-keying, keying and releasing key frames of one hand (the paper's §IV-A, §IV-C).
#include "solver/key_frames.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

namespace ph::solver {
namespace {

// Notes of the same hand this close in onset shape the hand around the black keys.
constexpr double kContextWindowS = 0.25;
// Notes of the same hand struck this close together are one chord (StrikeContext).
constexpr double kChordWindowS = 0.010;

bool Playable(const scores::Note& n) {
  return n.finger && *n.finger >= 1 && *n.finger <= 5 && Keyboard::HasKey(n.pitch);
}

int Priority(FingerRole role) {
  switch (role) {
    case FingerRole::kFree:
      return 0;
    case FingerRole::kReleased:
    case FingerRole::kTransit:
      return 1;
    case FingerRole::kPreKeying:
      return 2;
    case FingerRole::kKeying:
    case FingerRole::kHolding:
      return 3;
  }
  return 0;
}

// Sorted times with neighbours closer than merge_s collapsed onto the earliest.
std::vector<double> MergeTimes(std::vector<double> times, double merge_s) {
  std::sort(times.begin(), times.end());
  std::vector<double> out;
  for (double t : times)
    if (out.empty() || t - out.back() > merge_s) out.push_back(t);
  return out;
}

// The latest of `sorted` strictly before t − merge_s, or −inf.
double LatestBefore(const std::vector<double>& sorted, double t, double merge_s) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), t - merge_s);
  return it == sorted.begin() ? -INFINITY : *(it - 1);
}

}  // namespace

std::vector<double> PlayedReleases(const scores::Performance& performance,
                                   const KeyFrameOptions& options) {
  const std::vector<scores::Note>& notes = performance.notes;
  std::vector<double> release(notes.size());
  std::array<int, 128> next{};  // by pitch: the next note's index, scanning backwards
  next.fill(-1);
  std::array<std::array<int, kNumFingers>, 2> next_finger;  // by hand and finger, likewise
  for (auto& hand : next_finger)
    hand.fill(-1);
  for (std::size_t k = notes.size(); k-- > 0;) {
    const scores::Note& n = notes[k];
    release[k] = n.release_s;
    if (n.pitch < 0 || n.pitch > 127) continue;
    const int j = next[n.pitch];
    // Struck again before the key could be back up: let it rise first.
    if (j >= 0 && notes[j].onset_s - n.release_s < options.release_lift_s + options.merge_s)
      release[k] = std::min(n.release_s, std::max(0.5 * (n.onset_s + notes[j].onset_s),
                                                  notes[j].onset_s - options.repeat_gap_s));
    next[n.pitch] = static_cast<int>(k);
    if (!n.finger || *n.finger < 1 || *n.finger > kNumFingers) continue;
    int& same = next_finger[n.hand == scores::Hand::kLeft][*n.finger - 1];
    // The same finger goes on to another key at once (legato): it lets go in time to get there.
    if (same >= 0 && notes[same].pitch != n.pitch &&
        notes[same].onset_s - release[k] < options.finger_transfer_s)
      release[k] = std::min(release[k], std::max(0.5 * (n.onset_s + notes[same].onset_s),
                                                 notes[same].onset_s - options.finger_transfer_s));
    same = static_cast<int>(k);
  }
  return release;
}

std::vector<Eigen::Vector3d> StrikePoints(const scores::Performance& performance,
                                          const Keyboard& keyboard) {
  const std::vector<scores::Note>& notes = performance.notes;
  std::vector<Eigen::Vector3d> points(notes.size(), Eigen::Vector3d::Zero());
  std::vector<int> neighbours, chord;
  std::size_t first = 0;  // notes are sorted by onset: a sliding window
  for (std::size_t i = 0; i < notes.size(); ++i) {
    if (!Playable(notes[i])) continue;
    while (notes[first].onset_s < notes[i].onset_s - kContextWindowS)
      ++first;
    neighbours.clear();
    chord.clear();
    for (std::size_t j = first; j < notes.size(); ++j) {
      if (notes[j].onset_s > notes[i].onset_s + kContextWindowS) break;
      if (j == i || notes[j].hand != notes[i].hand) continue;
      neighbours.push_back(notes[j].pitch);
      if (std::abs(notes[j].onset_s - notes[i].onset_s) <= kChordWindowS)
        chord.push_back(notes[j].pitch);
    }
    points[i] = keyboard.StrikePoint(notes[i].pitch, {*notes[i].finger, neighbours, chord});
  }
  return points;
}

std::vector<KeyFrame> PlanKeyFrames(const scores::Performance& performance, scores::Hand hand,
                                    const Keyboard& keyboard, const KeyFrameOptions& options,
                                    std::vector<std::string>* warnings) {
  const std::vector<scores::Note>& notes = performance.notes;
  const double merge = options.merge_s;
  std::vector<int> mine;
  for (std::size_t i = 0; i < notes.size(); ++i) {
    if (notes[i].hand != hand) continue;
    if (Playable(notes[i])) {
      mine.push_back(static_cast<int>(i));
    } else if (warnings) {
      warnings->push_back(notes[i].where.ToString() + ": note " + notes[i].ToString() +
                          " has no finger or no key; not played");
    }
  }
  const std::vector<Eigen::Vector3d> strike = StrikePoints(performance, keyboard);

  const std::vector<double> release = PlayedReleases(performance, options);

  // Keying and releasing moments come straight from the score.
  std::vector<double> anchors;
  for (int i : mine) {
    anchors.push_back(notes[i].onset_s);
    anchors.push_back(release[i]);
  }
  anchors = MergeTimes(anchors, merge);

  // The lift after each release.
  std::vector<double> bounds = anchors;
  for (int i : mine)
    bounds.push_back(release[i] + options.release_lift_s);
  bounds = MergeTimes(bounds, merge);

  // Pre-keying moments, squeezed in dense passages (see the header).
  std::vector<double> pre(notes.size(), NAN);
  if (options.pre_keying) {
    std::array<double, kNumFingers> finger_release;
    finger_release.fill(-INFINITY);
    for (int i : mine) {
      const scores::Note& n = notes[i];
      double& last = finger_release[*n.finger - 1];
      const double bound =
          std::max(LatestBefore(anchors, n.onset_s, merge), last <= n.onset_s ? last : -INFINITY);
      // Never in the first half of the time since that bound: the hand moves on from the
      // previous frame's pose no faster than it comes down onto this key.
      double t = std::max(n.onset_s - options.pre_keying_s, 0.5 * (bound + n.onset_s));
      if (!std::isfinite(t)) t = n.onset_s - options.pre_keying_s;
      if (n.onset_s - t >= options.min_pre_keying_s) pre[i] = t;
      last = std::max(last, release[i]);
    }
  }

  std::vector<double> times = bounds;
  for (int i : mine)
    if (!std::isnan(pre[i])) times.push_back(pre[i]);
  times = MergeTimes(times, merge);

  std::vector<KeyFrame> frames(times.size());
  for (std::size_t f = 0; f < times.size(); ++f)
    frames[f].time_s = times[f];
  // Frame index range [begin, end) with begin_t − merge ≤ t < end_t − merge, i.e. the frames of
  // [begin_t, end_t) up to merging.
  auto frame_at = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t - merge) -
                                    times.begin());
  };
  auto assign = [&](std::size_t f, int note, FingerRole role, const Eigen::Vector3d& p) {
    FingerTarget& target = frames[f].fingers[*notes[note].finger - 1];
    if (Priority(role) < Priority(target.role)) return;
    // Equal priority: the later note (the one being struck) wins.
    if (Priority(role) == Priority(target.role) && target.note > note) return;
    target = {role, notes[note].pitch, note, p};
  };
  const Eigen::Vector3d over(0, options.over_m, 0);
  for (int i : mine) {
    const scores::Note& n = notes[i];
    const Eigen::Vector3d pressed = keyboard.PressedPoint(n.pitch, strike[i], 1.0);
    const Eigen::Vector3d above = strike[i] + over;
    const std::size_t on = frame_at(n.onset_s), off = frame_at(release[i]);
    const std::size_t lift = frame_at(release[i] + options.release_lift_s);
    if (!std::isnan(pre[i]))
      for (std::size_t f = frame_at(pre[i]); f < on; ++f)
        assign(f, i, FingerRole::kPreKeying, above);
    assign(on, i, FingerRole::kKeying, pressed);
    for (std::size_t f = on + 1; f <= off && f < frames.size(); ++f)
      assign(f, i, FingerRole::kHolding, pressed);
    if (lift < frames.size() && lift > off) assign(lift, i, FingerRole::kReleased, above);
  }
  // The other hand's notes, per key: from pre_keying_s + other_hand_s before the onset to the
  // lift.
  std::array<std::vector<std::pair<double, double>>, kNumKeys> others;
  for (std::size_t j = 0; j < notes.size(); ++j)
    if (notes[j].hand != hand && Playable(notes[j]))
      others[notes[j].pitch - kLowestPitch].emplace_back(
          notes[j].onset_s - options.pre_keying_s - options.other_hand_s,
          release[j] + options.release_lift_s);
  // A key struck again by another finger (a repeated note with a change of finger): the finger
  // that let it go gets out of the way instead of waiting over it, where the other one comes
  // down (two pads at one point made the IK jump between frames a millisecond apart and the
  // key went down 29 ms early: Für Elise corpus, A2 in bar 69, method A, group b). Likewise
  // a key the other hand comes to (KeyFrameOptions::other_hand_s).
  for (KeyFrame& frame : frames)
    for (FingerTarget& released : frame.fingers) {
      if (released.role != FingerRole::kReleased) continue;
      bool taken = false;
      for (const FingerTarget& other : frame.fingers)
        taken |= &other != &released && other.pitch == released.pitch &&
                 Priority(other.role) > Priority(FingerRole::kReleased);
      for (const auto& [from, to] : others[released.pitch - kLowestPitch])
        taken |= from <= frame.time_s && frame.time_s <= to;
      if (taken) released = FingerTarget{};
    }
  return frames;
}

}  // namespace ph::solver
