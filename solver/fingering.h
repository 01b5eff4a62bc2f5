// The fingering fallback: chooses every finger the score leaves out, keeping the given ones.
#pragma once

#include <vector>

#include "scores/performance.h"

namespace ph::solver {

// The weights of the ergonomic cost (fingering_cost.h). Points are Parncutt et al.'s (1997)
// "difficulty" units; distances are in semitones, the unit their span table was made in.
// (Physical distances on the keyboard, in mean semitones of 164.5 mm / 12, matched the corpus'
// human fingerings worse: 53 % against 64 % with the same weights.) The defaults were tuned on
// that corpus (tests/solver/fingering_corpus_test.cpp) where they differ from Parncutt's.
struct FingeringOptions {
  // Hand length, wrist crease to the middle fingertip (anatomy.md §1.1: 190 mm typical adult
  // male, 175 mm female). The span tables are for 190 mm and scale linearly with it.
  double hand_length_mm = 190;
  // Repeated notes closer together than this change fingers; slower ones keep the finger.
  double fast_repeat_s = 0.20;
  // Onsets closer than this in one hand are one chord (one Viterbi slice), s.
  double chord_tolerance_s = 0.01;
  // Parncutt's rules 1–3: points per semitone outside the comfortable span, below the
  // relaxed span and above it (the last two doubled for pairs without the thumb).
  double stretch_weight = 2.0;
  double small_span_weight = 1.0;
  double large_span_weight = 1.0;
  // Outside the practical span (a stretch beyond reach or a crossing other than thumb-under /
  // over-the-thumb): points per semitone.
  double impractical_weight = 10.0;
  // Rule 6: each use of finger 4 or 5 (Parncutt: 1).
  double weak_finger = 0.5;
  // Rules 8–11: 3 then 4; 4 on black after 3 on white; thumb on black (and per white neighbour);
  // 5 on black per white neighbour.
  double three_to_four = 1.0;
  double four_on_black = 1.0;
  double thumb_on_black = 1.0;
  double thumb_on_black_neighbour = 2.0;
  double five_on_black_neighbour = 2.0;
  // Rule 12: the thumb passes under / a finger over the thumb, same level (Parncutt: 1; 2 stands
  // in for his position-change rules, which need three notes); white thumb, other finger black.
  double thumb_passing = 2.0;
  double thumb_passing_black = 3.0;
  // The same finger on two different keys one after the other (a legato break).
  double same_finger = 4.0;
  // And when the second onset comes within fast_repeat_s, whatever the hand does (a hand shift
  // does not hide it): the finger must come out of one key and get into the next at once.
  double same_finger_fast = 4.0;
  // A repeated note: the same finger when fast, a change of finger when slow.
  double fast_repeat_same = 4.0;
  double slow_repeat_change = 1.0;
  // The hand may instead jump to a new position: this cost, plus shift_fast_s / (time between
  // the onsets) so that quick jumps cost more, replaces the span costs when cheaper.
  double shift = 8.0;
  double shift_fast_s = 1.0;
  // From or to a chord: points per semitone that the hand moves (the thumb position of a
  // relaxed hand fitted to the keys).
  double hand_move_weight = 1.0;
  // Within a chord, the span rules are multiplied by this.
  double chord_weight = 1.0;
};

enum class FingerSource { kGiven, kChosen };

// Fills the finger of every note of `performance` that has none (or an invalid one, outside
// 1..5), for each hand independently (the left hand mirrored), keeping every valid given finger
// as a fixed anchor. A dynamic programme over time slices: the notes of one hand starting
// together are one slice (at most five keys; more are split into consecutive slices), whose
// state is the assignment of fingers to its keys in pitch order (thumb lowest in the right
// hand, highest in the left); keys still held from earlier slices belong to the slice too and
// keep their fingers, so no finger is on two keys at once (as long as at most five keys are
// down together). Viterbi minimises the sum of the chord costs and of the
// transition costs of fingering_cost.h. Deterministic; linear in the number of notes.
// Returns, per note, whether its finger was given or chosen.
std::vector<FingerSource> AssignFingering(scores::Performance& performance,
                                          const FingeringOptions& options = {});

}  // namespace ph::solver
