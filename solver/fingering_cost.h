// The ergonomic cost of a fingering (Parncutt et al. 1997 rules, extended to chords and time).
#pragma once

#include <array>
#include <vector>

#include "solver/fingering.h"

namespace ph::solver::fingering {

// One key of a slice. `pos` is its MIDI pitch in semitones, negated for the left hand so that one
// right-hand rule set serves both hands.
struct SliceKey {
  int pitch = 60;
  double pos = 0;
  bool black = false;
  double release_s = 0;  // the latest release among the notes struck on this key
  // False for a key struck in an earlier slice and still held at this one's onset: its finger
  // is the one that struck it (`origin` names that stroke), and no other finger may take it.
  bool struck = true;
  int origin = 0;  // a number unique to the stroke, shared by the slices that hold the key
};

// The keys one hand holds down at an onset, sorted by pos (thumb side first), at most five:
// those struck then, and those still held from before (dropped when they would make more
// than five).
struct Slice {
  double onset_s = 0;
  std::vector<SliceKey> keys;
  std::vector<std::vector<int>> notes;  // per key, indices into Performance::notes (struck keys)
};

// Fingers 1..5 of keys[0..n) of a slice.
using FingerState = std::array<int, 5>;

// The span rules 1–3 (stretch, small span, large span, plus the practical limits) for finger
// `f_a` at `pos_a` and finger `f_b` at `pos_b` (f_a ≠ f_b), in points.
double SpanCost(int f_a, double pos_a, int f_b, double pos_b, const FingeringOptions& options);

// The cost of one slice on its own: the spans between its keys (held ones too), weak fingers and
// the thumb on the black keys it strikes.
double SliceCost(const Slice& slice, const FingerState& state, const FingeringOptions& options);

// The cost of going from slice `a` in state `sa` to the next slice `b` in state `sb`: the mean
// over the pairs (key of a, key struck in b) of the pair rules (or a hand shift, when cheaper),
// plus repeated notes; kIncompatible when a key held into b changes finger.
inline constexpr double kIncompatible = 1e6;
double TransitionCost(const Slice& a, const FingerState& sa, const Slice& b, const FingerState& sb,
                      const FingeringOptions& options);

}  // namespace ph::solver::fingering
