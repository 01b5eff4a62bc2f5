// Comparing our reading of a score with MuseScore 3's MIDI export of it, note for note.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scores/performance.h"
#include "tests/scores/midi_file.h"

namespace ph::testing {

// What the score writes on a <note> that MuseScore 3 plays differently from the notated
// rhythm (bit flags).
enum ScoreMark : unsigned {
  kMarkGrace = 1u << 0,      // <grace>: MuseScore gives it its own length and shifts the principal
  kMarkShortened = 1u << 1,  // staccato, staccatissimo, spiccato, detached-legato: shorter gate
  kMarkOrnament = 1u << 2,   // <ornaments> (trill, turn, mordent, tremolo, …): extra notes
  kMarkArpeggio = 1u << 3,   // <arpeggiate>: the chord is rolled, onsets spread
  kMarkGlissando = 1u << 4,  // <glissando>, <slide>: extra notes
  kMarkFermata = 1u << 5,    // <fermata>: not excluded, as MuseScore 3.2.3 does not stretch the
                             // time at the corpus' fermatas
  kMarkUnevenChord = 1u << 6,     // a chord whose notes differ in <duration>: MuseScore gives
                                  // every note of a chord the first one's length
  kMarkGracePrincipal = 1u << 7,  // the note or chord right after grace notes of its voice (cue
                                  // graces too: MuseScore plays them, we do not)
};

// The marks of the score's <note> elements by the line they start on (1-based) of the
// MusicXML document (the root file, for an .mxl). Notes sharing a line share their marks.
using ScoreMarks = std::map<int, unsigned>;

// The MusicXML document of `bytes`: the bytes themselves, or the root file of an .mxl.
// Throws ph::Error when an archive has no readable root file.
std::string RootDocument(std::string_view bytes, const std::string& name);

// Reads the marks of a MusicXML document (not an archive). Throws ph::Error when it does not
// parse.
ScoreMarks ReadScoreMarks(std::string_view document, const std::string& name);

// Why one of our notes is left out of a comparison.
enum class Exclusion {
  kNone,
  kGrace,           // a grace note
  kGracePrincipal,  // the note (or chord) a grace leads into: both readers delay it, differently
  kOrnament,        // ornament, tremolo, arpeggio or glissando: MuseScore plays other notes
  kSameKey,         // overlaps another of our notes of the same pitch (a unison of two voices,
                    // or a key struck while another voice holds it): MuseScore's MIDI export
                    // merges or cuts such notes, so there is no one-to-one pairing
};

struct AgreementOptions {
  double onset_tolerance_s = 0.002;  // |their onset - our onset| to count as the same press
  double release_fraction = 0.05;    // |their release - ours| as a fraction of our note's length
  // Excluded notes are then paired within this window, only so that their MuseScore notes are
  // not reported as extra.
  double excluded_window_s = 0.25;
  int max_listed = 8;  // unmatched notes listed in `mismatches`
};

struct Agreement {
  int ours = 0;               // our notes
  int excluded_grace = 0;     // grace notes and their principals
  int excluded_ornament = 0;  // ornaments, tremolos, arpeggios, glissandos
  int excluded_same_key = 0;  // overlapping notes of one pitch
  int compared = 0;           // ours - excluded: compared for onset and pitch
  int onset_matched = 0;      // of `compared`, a MuseScore note of that pitch within tolerance
  int release_compared = 0;   // matched notes without a shortening articulation or an
                              // uneven chord
  int release_matched = 0;    // of those, the release within release_fraction
  int grace_matched = 0;      // of the excluded grace notes and principals, those MuseScore plays
                              // at the same onset within tolerance anyway (for information)
  int theirs = 0;             // MuseScore's notes
  int theirs_unmatched = 0;   // MuseScore notes paired with none of ours
  double offset_s = 0;        // their first onset minus ours, subtracted from theirs
  std::vector<std::string> mismatches;  // the first unmatched or mis-released notes, described

  double OnsetFraction() const { return compared ? double(onset_matched) / compared : 1.0; }
  double ReleaseFraction() const {
    return release_compared ? double(release_matched) / release_compared : 1.0;
  }
  std::string ToString() const;
};

// Matches our notes to MuseScore's, greedily by pitch and nearest onset (both sorted), after
// aligning the first onsets. `marks` come from ReadScoreMarks of the same score.
Agreement Compare(const scores::Performance& ours, const MidiFile& theirs, const ScoreMarks& marks,
                  const AgreementOptions& options = {});

// True when `mscore3` is an executable on PATH.
bool HaveMuseScore();

// MuseScore 3's MIDI export of `score`, cached in `cache_dir` under a hash of the score's bytes
// (so an edited score is converted again). Runs `mscore3 -o` when not cached. Throws ph::Error
// when MuseScore fails.
std::filesystem::path MuseScoreMidi(const std::filesystem::path& score,
                                    const std::filesystem::path& cache_dir);

// FNV-1a, 64 bits, of `bytes`: the cache key.
std::uint64_t HashBytes(std::string_view bytes);

}  // namespace ph::testing
