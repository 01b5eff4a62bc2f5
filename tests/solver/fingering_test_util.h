// Performances built by hand for the fingering tests and benchmark.
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "scores/performance.h"

namespace ph::solver::testing {

// Adds a note of `hand` from onset_s for duration_s.
inline void AddNote(scores::Performance& p, int pitch, double onset_s, double duration_s,
                    scores::Hand hand = scores::Hand::kRight,
                    std::optional<int> finger = std::nullopt) {
  scores::Note n;
  n.pitch = pitch;
  n.onset_s = onset_s;
  n.release_s = onset_s + duration_s;
  n.hand = hand;
  n.finger = finger;
  p.notes.push_back(n);
}

// Sorts the notes as Performance promises: by onset, then pitch.
inline void SortNotes(scores::Performance& p) {
  std::stable_sort(p.notes.begin(), p.notes.end(), [](const auto& a, const auto& b) {
    return a.onset_s != b.onset_s ? a.onset_s < b.onset_s : a.pitch < b.pitch;
  });
}

// The fingers of the notes of one hand in order.
inline std::vector<int> Fingers(const scores::Performance& p, scores::Hand hand) {
  std::vector<int> f;
  for (const auto& n : p.notes)
    if (n.hand == hand) f.push_back(n.finger.value_or(0));
  return f;
}

}  // namespace ph::solver::testing
