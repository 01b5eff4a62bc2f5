// The cost terms of fingering_cost.h; Parncutt et al. (1997), "An ergonomic model of keyboard
// fingering for melodic fragments", Music Perception 14(4):341–382, Table 1 and rules 1–12.
#include "solver/fingering_cost.h"

#include <algorithm>
#include <cmath>

namespace ph::solver::fingering {
namespace {

// Parncutt et al.'s Table 1 for the right hand, in semitones: the span from the lower- to the
// higher-numbered finger of a pair (negative: the pair crosses, which only the thumb can do).
struct SpanLimits {
  double min_prac, min_comf, min_rel, max_rel, max_comf, max_prac;
};
// Indexed [lower finger - 1][higher finger - 1].
constexpr SpanLimits kSpans[5][5] = {
    {{},
     {-5, -3, 1, 5, 8, 10},
     {-4, -2, 3, 7, 10, 12},
     {-3, -1, 5, 9, 12, 14},
     {-1, 1, 7, 10, 13, 15}},
    {{}, {}, {1, 1, 1, 2, 3, 5}, {1, 1, 3, 4, 5, 7}, {2, 2, 5, 6, 8, 10}},
    {{}, {}, {}, {1, 1, 1, 2, 2, 4}, {1, 1, 3, 4, 5, 7}},
    {{}, {}, {}, {}, {1, 1, 1, 2, 3, 5}},
    {},
};
// The reference hand of the table (anatomy.md §1.1's typical adult hand).
constexpr double kReferenceHandMm = 190;

double Below(double value, double limit) {
  return std::max(0.0, limit - value);
}
double Above(double value, double limit) {
  return std::max(0.0, value - limit);
}

// Rules 8–12 for a pair of successive keys (ka with fa, then kb with fb), fa ≠ fb.
double SequenceRules(const SliceKey& ka, int fa, const SliceKey& kb, int fb,
                     const FingeringOptions& o) {
  double cost = 0;
  if (fa == 3 && fb == 4) cost += o.three_to_four;      // rule 8
  if ((fa == 3 && fb == 4 && !ka.black && kb.black) ||  // rule 9
      (fa == 4 && fb == 3 && ka.black && !kb.black))
    cost += o.four_on_black;
  if ((fa == 1 && ka.black && !kb.black) || (fb == 1 && kb.black && !ka.black))
    cost += o.thumb_on_black_neighbour;  // rule 10
  if ((fa == 5 && ka.black && !kb.black) || (fb == 5 && kb.black && !ka.black))
    cost += o.five_on_black_neighbour;  // rule 11
  // Rule 12: a crossing (the thumb on the far side of the other finger).
  if (fa == 1 || fb == 1) {
    const bool crossed = (fa == 1) ? kb.pos < ka.pos : ka.pos < kb.pos;
    if (crossed) {
      const SliceKey& lower = ka.pos < kb.pos ? ka : kb;
      const SliceKey& upper = ka.pos < kb.pos ? kb : ka;
      cost += (!lower.black && upper.black) ? o.thumb_passing_black : o.thumb_passing;
    }
  }
  return cost;
}

// Where finger f lies, relative to the thumb, in a relaxed hand over the white keys (one white
// key a finger, 12/7 semitones on average), semitones.
constexpr double kRelaxedOffset[5] = {0, 12.0 / 7, 24.0 / 7, 36.0 / 7, 48.0 / 7};

// The thumb's position of the relaxed hand that best fits a slice in a state: the mean over its
// keys of pos − kRelaxedOffset[finger].
double HandPosition(const Slice& slice, const FingerState& state) {
  double sum = 0;
  for (std::size_t k = 0; k < slice.keys.size(); ++k)
    sum += slice.keys[k].pos - kRelaxedOffset[state[k] - 1];
  return sum / static_cast<double>(slice.keys.size());
}

}  // namespace

double SpanCost(int f_a, double pos_a, int f_b, double pos_b, const FingeringOptions& o) {
  if (f_a > f_b) {
    std::swap(f_a, f_b);
    std::swap(pos_a, pos_b);
  }
  const SpanLimits& s = kSpans[f_a - 1][f_b - 1];
  const double scale = o.hand_length_mm / kReferenceHandMm;
  const double span = (pos_b - pos_a) / scale;
  const double relaxed_weight = f_a == 1 ? 1.0 : 2.0;
  double cost = o.stretch_weight * (Below(span, s.min_comf) + Above(span, s.max_comf));  // 1
  cost += relaxed_weight * o.small_span_weight * Below(span, s.min_rel);                 // 2
  cost += relaxed_weight * o.large_span_weight * Above(span, s.max_rel);                 // 3
  cost += o.impractical_weight * (Below(span, s.min_prac) + Above(span, s.max_prac));
  return cost;
}

double SliceCost(const Slice& slice, const FingerState& state, const FingeringOptions& o) {
  double cost = 0;
  const int n = static_cast<int>(slice.keys.size());
  for (int i = 0; i < n; ++i) {
    const SliceKey& key = slice.keys[i];
    if (key.struck && state[i] >= 4) cost += o.weak_finger;                  // rule 6
    if (key.struck && state[i] == 1 && key.black) cost += o.thumb_on_black;  // rule 10
    for (int j = i + 1; j < n; ++j) {
      if (state[i] == state[j]) {
        cost += o.impractical_weight;  // one finger on two keys: only when the score says so
        continue;
      }
      cost += o.chord_weight * SpanCost(state[i], key.pos, state[j], slice.keys[j].pos, o);
    }
  }
  return cost;
}

double TransitionCost(const Slice& a, const FingerState& sa, const Slice& b, const FingerState& sb,
                      const FingeringOptions& o) {
  const double ioi_s = std::max(b.onset_s - a.onset_s, 1e-3);
  const bool fast = ioi_s < o.fast_repeat_s;
  double moves = 0;  // the pair rules, replaceable by a shift of the hand
  double fixed = 0;  // repeated notes, whatever the hand does
  int pairs = 0;
  const int na = static_cast<int>(a.keys.size());
  const int nb = static_cast<int>(b.keys.size());
  for (int j = 0; j < nb; ++j) {
    const SliceKey& kb = b.keys[j];
    if (!kb.struck) {
      // A held key keeps its finger (BuildSlices holds a key only if `a` has it).
      for (int i = 0; i < na; ++i)
        if (a.keys[i].origin == kb.origin && sa[i] != sb[j]) return kIncompatible;
      continue;
    }
    for (int i = 0; i < na; ++i) {
      const SliceKey& ka = a.keys[i];
      ++pairs;
      if (ka.pitch == kb.pitch) {
        if (sa[i] == sb[j]) {
          fixed += fast ? o.fast_repeat_same : 0.0;
        } else {
          fixed += fast ? 0.0 : o.slow_repeat_change;
        }
        continue;
      }
      if (sa[i] == sb[j]) {
        moves += o.same_finger;
        fixed += fast ? o.same_finger_fast : 0.0;
        continue;
      }
      moves += SpanCost(sa[i], ka.pos, sb[j], kb.pos, o) + SequenceRules(ka, sa[i], kb, sb[j], o);
    }
  }
  if (pairs == 0) return 0;
  const double shift = o.shift + o.shift_fast_s / ioi_s;
  if (na > 1 || nb > 1) {
    // With a chord on either side the fingers move together: price the hand's displacement
    // instead of pairing every key with every key (which would fault parallel chords).
    moves = o.hand_move_weight * std::abs(HandPosition(b, sb) - HandPosition(a, sa));
    return std::min(moves, shift) + fixed / pairs;
  }
  return std::min(moves / pairs, shift) + fixed / pairs;
}

}  // namespace ph::solver::fingering
