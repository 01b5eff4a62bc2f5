// Reading MusicXML (.musicxml, .xml, .mxl) into a Performance.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "scores/performance.h"

namespace ph::scores {

struct ReadOptions {
  // Play repeats, endings, D.C./D.S./Fine/Coda as a performer would; false reads the score as
  // written, once from start to end.
  bool unfold_repeats = true;
  // Tempo in quarter notes per minute when the score gives none before its first note.
  double default_tempo_bpm = 120;
  // Grace notes, timed as MuseScore 3 plays them. Grace notes belong to the next chord of
  // their voice in the measure (after-graces: to the chord before them, when none follows).
  // Those before a chord sound from its beat and delay it; those after take its end. With
  // nb grace chords before and na after a chord of notated length L (seconds):
  // - acciaccatura (a slashed eighth, MuseScore's only acciaccatura): each lasts
  //   grace_duration_s, together at most grace_max_fraction × L;
  // - otherwise (appoggiaturas) they share s × L × nb/(nb+na) before and s × L × na/(nb+na)
  //   after, with s = 1/2 (2/3 for a dotted chord, 4/7 double-dotted); after an acciaccatura,
  //   the after-graces get s × L.
  // A grace note with no chord to lean on lasts grace_duration_s from its own position.
  double grace_duration_s = 0.065;
  double grace_max_fraction = 0.5;
  // Velocity when no dynamics are given (mf).
  int default_velocity = 80;

  // Which hand plays what. kAuto: a part with two (or more) staves gives staff 1 to the right
  // hand and the others to the left, each note following its own <staff> (cross-staff notes
  // change hands); with exactly two single-staff parts the first is the right hand and the
  // second the left; any other single-staff part (a lone one, or three or more parts, e.g.
  // an ensemble score) goes by its first clef: F clef left, any other clef right. kSwapped
  // exchanges the hands kAuto gives.
  enum class HandAssignment { kAuto, kAllRight, kAllLeft, kSwapped };
  HandAssignment hands = HandAssignment::kAuto;

  // A note duration before any <divisions> is an error when true; when false (as MuseScore
  // reads such files) the note's <type>, dots and time-modification give its length, with a
  // warning, and only a duration nothing can time (backup, forward, a note without <type>) is
  // an error.
  bool strict_divisions = false;

  // Fingering: the first <technical><fingering> of a note that is a finger 1-5 (a
  // substitution "3-1" or substitution="yes" keeps the finger that presses the key; other
  // values are dropped with a warning; <frame-note> fingerings are guitar frames, ignored).
  // Several fingerings on one note keep the first, except when that note belongs to a chord
  // whose other notes have none and the count equals the chord's size (Finale and Sibelius
  // write a chord's fingering so): with spread_chord_fingerings they go to the chord's notes
  // from the lowest pitch up (ordered by default-y when every fingering has one).
  bool spread_chord_fingerings = true;

  // Refuse .mxl archives whose root file inflates past this size, and files (of either kind)
  // larger than max_file_bytes.
  std::size_t max_inflated_bytes = 64u << 20;
  std::size_t max_file_bytes = 256u << 20;
};

// Reads the score at `path` (score-partwise or score-timewise, .musicxml/.xml or .mxl).
// Key presses are at sounding pitch (<transpose> applied; microtones round to the nearest
// key, a quarter tone toward the natural, with a warning); rests and unpitched notes press
// no key (cue-sized notes do: exporters write a piano's small notes so). Velocity comes from
// the note's `dynamics` attribute, else the latest <sound dynamics> (percent of 90) or
// dynamics mark (ppp 16 … mf 80, f 96 … fff 126, as MuseScore) of its part, else
// default_velocity. Tempo comes from <sound tempo> or <metronome>; of several marks at one
// position the last (last part, last in the document) wins; after a jump back (repeat, D.C.,
// D.S.) the last tempo played goes on unless the target measure has a mark on its first beat
// (the start of the piece always has one: default_tempo_bpm when none is written), as
// MuseScore 3 plays it. A direction's <offset sound="yes"> (or its <sound>'s <offset>) moves
// its tempo and dynamics by that many divisions, within the measure; a plain <offset> only
// moves the printed mark (MusicXML; MuseScore ignores both). Each measure lasts as long as the
// furthest time any part reaches in it (an empty measure: its time signature). Warnings list what
// was read but looks wrong (fingerings dropped, ties never stopped, pitches off the keyboard…).
// Throws ph::Error ("file:line:col: what is wrong") on bad input.
Performance ReadPerformance(const std::filesystem::path& path, const ReadOptions& options = {});

// Reads a score already in memory: the bytes of a MusicXML document (UTF-8 or UTF-16 with BOM)
// or of an .mxl archive (detected by its zip signature). `name` is used in error messages.
Performance ReadPerformanceFromBytes(std::string_view bytes, const std::string& name,
                                     const ReadOptions& options = {});

}  // namespace ph::scores
