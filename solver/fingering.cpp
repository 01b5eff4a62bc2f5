// AssignFingering: slices of each hand, their candidate finger states, and the Viterbi search.
#include "solver/fingering.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>

#include "core/check.h"
#include "solver/fingering_cost.h"
#include "solver/keyboard.h"

namespace ph::solver {
namespace {

using fingering::FingerState;
using fingering::Slice;
using fingering::SliceKey;

constexpr int kMaxChord = 5;

bool ValidFinger(const std::optional<int>& f) {
  return f && *f >= 1 && *f <= 5;
}

// The key's position in semitones (its MIDI number), mirrored for the left hand.
double Position(int pitch, scores::Hand hand) {
  return hand == scores::Hand::kLeft ? -pitch : pitch;
}

// Orders a slice's keys (and their notes) by position, thumb side first.
void SortByPosition(Slice& slice) {
  std::vector<std::size_t> idx(slice.keys.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    idx[i] = i;
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return slice.keys[a].pos < slice.keys[b].pos; });
  Slice sorted;
  sorted.onset_s = slice.onset_s;
  for (std::size_t i : idx) {
    sorted.keys.push_back(slice.keys[i]);
    sorted.notes.push_back(std::move(slice.notes[i]));
  }
  slice = std::move(sorted);
}

// The slices of one hand in time order: notes starting within chord_tolerance_s of the first
// note of a slice join it; a key struck twice at once (two voices) is one key. Keys of the
// previous slice still held at this onset (released later than chord_tolerance_s after it)
// join as held keys, unless struck again or unless that would make more than five keys.
std::vector<Slice> BuildSlices(const scores::Performance& p, scores::Hand hand,
                               const FingeringOptions& o) {
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(p.notes.size()); ++i)
    if (p.notes[i].hand == hand) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return p.notes[a].onset_s < p.notes[b].onset_s; });
  std::vector<Slice> slices;
  int next_origin = 0;
  for (std::size_t first = 0; first < order.size();) {
    const double onset = p.notes[order[first]].onset_s;
    std::map<double, std::vector<int>> by_pos;  // the struck keys, thumb side first
    std::size_t last = first;
    for (; last < order.size() && p.notes[order[last]].onset_s - onset <= o.chord_tolerance_s;
         ++last) {
      const scores::Note& n = p.notes[order[last]];
      by_pos[Position(n.pitch, hand)].push_back(order[last]);
    }
    std::vector<SliceKey> held;
    if (!slices.empty()) {
      for (const SliceKey& k : slices.back().keys)
        if (k.release_s > onset + o.chord_tolerance_s && !by_pos.count(k.pos)) {
          held.push_back(k);
          held.back().struck = false;
        }
    }
    if (by_pos.size() + held.size() > static_cast<std::size_t>(kMaxChord)) held.clear();
    // More than five keys struck at once: consecutive slices of at most five, thumb side first.
    Slice slice;
    slice.onset_s = onset;
    for (const auto& [pos, notes] : by_pos) {
      if (static_cast<int>(slice.keys.size()) == kMaxChord) {
        slices.push_back(std::move(slice));
        slice = Slice{};
        slice.onset_s = onset;
      }
      SliceKey key;
      key.pitch = p.notes[notes.front()].pitch;
      key.pos = pos;
      key.black = IsBlackPitch(key.pitch);
      key.origin = next_origin++;
      for (int n : notes)
        key.release_s = std::max(key.release_s, p.notes[n].release_s);
      slice.keys.push_back(key);
      slice.notes.push_back(notes);
    }
    for (const SliceKey& k : held) {
      slice.keys.push_back(k);
      slice.notes.emplace_back();
    }
    SortByPosition(slice);
    slices.push_back(std::move(slice));
    first = last;
  }
  return slices;
}

// The given finger of each key of a slice (0 when none; the first valid one of its notes).
std::vector<int> Anchors(const scores::Performance& p, const Slice& slice) {
  std::vector<int> anchors(slice.keys.size(), 0);
  for (std::size_t k = 0; k < slice.keys.size(); ++k)
    for (int n : slice.notes[k])
      if (ValidFinger(p.notes[n].finger) && anchors[k] == 0) anchors[k] = *p.notes[n].finger;
  return anchors;
}

// Every state that keeps the fixed fingers (`fixed[k]` ≠ 0: given by the score, or the finger
// holding a key from before): first with the struck keys' fingers rising across them (the only
// shape a struck chord takes; held keys may sit anywhere, SpanCost prices a crossing) and all
// fingers distinct; failing that (given fingers that cross), any order with distinct fingers;
// failing that (one finger given two keys), free keys distinct among themselves.
void AddStates(const Slice& slice, const std::vector<int>& fixed,
               std::vector<FingerState>& states) {
  const int n = static_cast<int>(fixed.size());
  const std::size_t before = states.size();
  for (int mode = 0; mode < 3 && states.size() == before; ++mode) {
    FingerState s{};
    auto recurse = [&](auto&& self, int k, int used, int last_struck) -> void {
      if (k == n) {
        states.push_back(s);
        return;
      }
      const bool struck = slice.keys[k].struck;
      for (int f = 1; f <= 5; ++f) {
        if (fixed[k] != 0 && f != fixed[k]) continue;
        if (mode == 0 && struck && f <= last_struck) continue;
        const bool free_key = fixed[k] == 0;
        if (mode < 2 && (used & (1 << f))) continue;
        if (mode == 2 && free_key && (used & (1 << f))) continue;
        s[k] = f;
        self(self, k + 1, used | (free_key || mode < 2 ? (1 << f) : 0), struck ? f : last_struck);
      }
    };
    recurse(recurse, 0, 0, 0);
  }
}

// The states of slice t: for a slice holding keys from the previous one, those that keep the
// fingers of some state of the previous slice on them (sorted, without repeats).
std::vector<FingerState> States(const scores::Performance& p, const Slice& slice,
                                const Slice* previous,
                                const std::vector<FingerState>* previous_states) {
  const std::vector<int> anchors = Anchors(p, slice);
  std::vector<FingerState> states;
  std::vector<std::pair<int, int>> held;  // (key here, key in previous)
  for (int k = 0; k < static_cast<int>(slice.keys.size()); ++k) {
    if (slice.keys[k].struck) continue;
    PH_CHECK(previous != nullptr);
    for (int j = 0; j < static_cast<int>(previous->keys.size()); ++j)
      if (previous->keys[j].origin == slice.keys[k].origin) held.emplace_back(k, j);
  }
  if (held.empty()) {
    AddStates(slice, anchors, states);
  } else {
    for (const FingerState& r : *previous_states) {
      std::vector<int> fixed = anchors;
      for (const auto& [k, j] : held)
        fixed[k] = r[j];
      AddStates(slice, fixed, states);
    }
    std::sort(states.begin(), states.end());
    states.erase(std::unique(states.begin(), states.end()), states.end());
  }
  PH_CHECK(!states.empty());
  return states;
}

// Viterbi over the slices of one hand; writes the chosen fingers into `p`.
void FingerHand(scores::Performance& p, scores::Hand hand, const FingeringOptions& o) {
  const std::vector<Slice> slices = BuildSlices(p, hand, o);
  if (slices.empty()) return;
  std::vector<std::vector<FingerState>> states(slices.size());
  std::vector<std::vector<double>> cost(slices.size());
  std::vector<std::vector<int>> back(slices.size());
  for (std::size_t t = 0; t < slices.size(); ++t) {
    states[t] = t == 0 ? States(p, slices[t], nullptr, nullptr)
                       : States(p, slices[t], &slices[t - 1], &states[t - 1]);
    cost[t].assign(states[t].size(), 0.0);
    back[t].assign(states[t].size(), 0);
    for (std::size_t s = 0; s < states[t].size(); ++s) {
      double best = 0;
      if (t > 0) {
        best = std::numeric_limits<double>::infinity();
        for (std::size_t r = 0; r < states[t - 1].size(); ++r) {
          const double c =
              cost[t - 1][r] + fingering::TransitionCost(slices[t - 1], states[t - 1][r], slices[t],
                                                         states[t][s], o);
          if (c < best) {
            best = c;
            back[t][s] = static_cast<int>(r);
          }
        }
      }
      cost[t][s] = best + fingering::SliceCost(slices[t], states[t][s], o);
    }
  }
  // Trace back the cheapest path (the first of equal costs: deterministic).
  const auto& last = cost.back();
  int s = static_cast<int>(std::min_element(last.begin(), last.end()) - last.begin());
  for (std::size_t t = slices.size(); t-- > 0;) {
    for (std::size_t k = 0; k < slices[t].keys.size(); ++k)
      for (int n : slices[t].notes[k])
        if (!ValidFinger(p.notes[n].finger)) p.notes[n].finger = states[t][s][k];
    s = back[t][s];
  }
}

}  // namespace

std::vector<FingerSource> AssignFingering(scores::Performance& performance,
                                          const FingeringOptions& options) {
  std::vector<FingerSource> sources(performance.notes.size(), FingerSource::kChosen);
  for (std::size_t i = 0; i < performance.notes.size(); ++i)
    if (ValidFinger(performance.notes[i].finger)) sources[i] = FingerSource::kGiven;
  FingerHand(performance, scores::Hand::kRight, options);
  FingerHand(performance, scores::Hand::kLeft, options);
  for (const scores::Note& n : performance.notes)
    PH_CHECK(ValidFinger(n.finger));
  return sources;
}

}  // namespace ph::solver
