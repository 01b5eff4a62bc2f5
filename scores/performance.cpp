// Small helpers of Performance and Note.
#include "scores/performance.h"

#include <algorithm>
#include <cstdio>

namespace ph::scores {

const char* ToString(Hand hand) {
  return hand == Hand::kRight ? "right" : "left";
}

std::string Note::ToString() const {
  char buf[160];
  std::snprintf(
      buf, sizeof buf, "pitch %d %s hand, %.3f-%.3f s, measure %s, finger %s", pitch,
      scores::ToString(hand), onset_s, release_s,
      measure_number.empty() ? std::to_string(measure + 1).c_str() : measure_number.c_str(),
      finger ? std::to_string(*finger).c_str() : "-");
  return buf;
}

int Performance::CountNotes(Hand hand) const {
  return static_cast<int>(
      std::count_if(notes.begin(), notes.end(), [&](const Note& n) { return n.hand == hand; }));
}

int Performance::CountFingered() const {
  return static_cast<int>(std::count_if(notes.begin(), notes.end(),
                                        [](const Note& n) { return n.finger.has_value(); }));
}

}  // namespace ph::scores
