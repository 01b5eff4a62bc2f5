// The score as written, before repeats are unfolded: per part, per measure, notes and marks at
// positions in quarter notes from the start of their measure.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scores/performance.h"

namespace ph::scores {

// One <note> that sounds (pitched, not a rest; cue-sized notes included).
struct WrittenNote {
  int pitch = 60;         // MIDI note number
  double onset_q = 0;     // quarter notes from the measure start
  double duration_q = 0;  // notated length in quarter notes; 0 for grace notes
  int staff = 1;
  int voice = 1;
  int dots = 0;  // dots of the notated type (for appoggiatura lengths)
  bool tie_start = false;
  bool tie_stop = false;
  bool grace = false;
  bool acciaccatura = false;  // a slashed eighth grace note (MuseScore's acciaccatura)
  int chord = -1;             // index of its chord within the measure (chord members share it)
  int principal = -1;         // for a grace note: the chord it ornaments, -1 when none
  bool after_grace = false;   // the grace note follows its principal instead of preceding it
  std::optional<int> finger;  // 1…5
  std::vector<int> stacked_fingers;  // several fingerings on this note, bottom to top
  std::optional<int> velocity;       // from the note's own `dynamics` attribute
  SourceLocation where;
};

// A tempo (quarter notes per minute) or a velocity taking effect at `onset_q` in a measure.
struct WrittenMark {
  double onset_q = 0;
  double value = 0;
};

// What a measure says about the order of performance (see repeat_unfolder.h).
struct MeasureFlow {
  bool repeat_forward = false;  // |: at its start
  int repeat_times = 0;         // :| at its end, played this many times in all; 0 when none
  bool repeat_times_given = false;
  std::vector<int> ending;  // numbers of the ending starting here ("1, 2"); may be empty
  bool ending_starts = false;
  bool ending_ends = false;  // type stop or discontinue
  std::string segno;         // <sound segno=..>: a D.S. target
  std::string coda;          // <sound coda=..>: a To Coda target
  std::string dalsegno;      // <sound dalsegno=..>: jump at the end of this measure
  std::string tocoda;        // <sound tocoda=..>: jump after a D.C./D.S.
  bool dacapo = false;
  bool fine = false;
  SourceLocation where;
};

struct WrittenMeasure {
  std::string number;           // the `number` attribute
  double length_q = 0;          // the furthest time reached in it
  double time_signature_q = 0;  // the time signature's length, 0 when unknown
  std::vector<WrittenNote> notes;
  std::vector<WrittenMark> tempos;      // quarter-note bpm
  std::vector<WrittenMark> velocities;  // MIDI velocity from dynamics
  MeasureFlow flow;
  SourceLocation where;
};

struct WrittenPart {
  Part info;
  bool bass_clef = false;  // the first clef of staff 1 is an F clef
  std::vector<WrittenMeasure> measures;
};

}  // namespace ph::scores
