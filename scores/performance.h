// Performance: every note of a piano score as a key press in seconds, with its tempo map.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace ph::scores {

enum class Hand { kRight, kLeft };

const char* ToString(Hand hand);

// One key press. Times are seconds from the start of the performance (after repeats are
// unfolded, when they are); tied notes are merged into one press.
struct Note {
  int pitch = 60;                // MIDI note number 0…127 (middle C = 60; A0 = 21, C8 = 108)
  double onset_s = 0;            // key goes down
  double release_s = 0;          // key comes up; > onset_s
  double onset_quarters = 0;     // the same onset in quarter notes of performed score time
  double duration_quarters = 0;  // notated length in quarter notes (ties summed)
  Hand hand = Hand::kRight;
  std::optional<int> finger;   // 1 thumb … 5 little finger; empty when the score gives none
  int velocity = 80;           // MIDI velocity 1…127
  int measure = 0;             // index of the measure as performed, from 0
  std::string measure_number;  // the measure's `number` attribute as written
  int part = 0;                // index of the part in the score, from 0
  int staff = 1;               // staff within the part, from 1
  int voice = 1;               // voice as written, 1 when absent
  bool grace = false;          // a grace note, given a short documented duration
  SourceLocation where;        // the <note> element (the first one, for ties)

  std::string ToString() const;
};

// From `onset_s` on, the tempo is `bpm` quarter notes per minute.
struct TempoChange {
  double onset_s = 0;
  double onset_quarters = 0;
  double bpm = 120;
};

// Something in the score that was read but needs a person's attention.
struct Warning {
  SourceLocation where;
  std::string message;

  std::string ToString() const { return where.ToString() + ": warning: " + message; }
};

struct Part {
  std::string id;    // the score-part id attribute, e.g. "P1"
  std::string name;  // part-name, may be empty
  int staves = 1;
};

struct Performance {
  std::string title;
  std::string source;  // the path the score was read from
  std::vector<Part> parts;
  std::vector<Note> notes;  // sorted by onset_s, then pitch
  // Notes of one pitch never overlap: a unison of two voices or parts is one press (the
  // longer), and a key struck again while still held is released at the new onset.
  std::vector<TempoChange> tempo_map;  // sorted, the first at 0 s; never empty
  double duration_s = 0;               // the end of the last note or measure, whichever is later
  std::vector<Warning> warnings;

  int CountNotes(Hand hand) const;
  int CountFingered() const;
};

}  // namespace ph::scores
