// Timing of the MusicXML reader: divisions, chords, backup/forward, tuplets, ties, tempo.
#include <gtest/gtest.h>

#include "scores/reader.h"
#include "tests/scores/reader_test_util.h"

namespace ph::scores {
namespace {

using testing::Backup;
using testing::Divisions;
using testing::Forward;
using testing::Measure;
using testing::Note;
using testing::Read;
using testing::Rest;
using testing::Score;
using testing::Tempo;

constexpr double kTol = 1e-9;

TEST(ReaderTiming, QuarterNotesAtDefaultTempo) {
  const Performance p = Read(Score(
      Measure("1", Divisions(1) + Note("C4", 1) + Note("D4", 1) + Note("E4", 1) + Note("F4", 1))));
  ASSERT_EQ(p.notes.size(), 4u);
  // 120 quarter notes per minute: 0.5 s each.
  const int pitches[] = {60, 62, 64, 65};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.notes[i].pitch, pitches[i]);
    EXPECT_NEAR(p.notes[i].onset_s, 0.5 * i, kTol);
    EXPECT_NEAR(p.notes[i].release_s, 0.5 * (i + 1), kTol);
    EXPECT_NEAR(p.notes[i].onset_quarters, i, kTol);
    EXPECT_EQ(p.notes[i].measure_number, "1");
  }
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 120);
  EXPECT_NEAR(p.duration_s, 2.0, kTol);
  EXPECT_EQ(p.title, "test");
}

TEST(ReaderTiming, DivisionsChangeMidPiece) {
  // Measure 1 counts 2 divisions a quarter, measure 2 counts 8.
  const Performance p = Read(Score(Measure("1", Divisions(2) + Note("C4", 4) + Note("D4", 4)) +
                                   Measure("2", Divisions(8) + Note("E4", 8) + Note("F4", 24))));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_NEAR(p.notes[1].onset_quarters, 2, kTol);
  EXPECT_NEAR(p.notes[2].onset_quarters, 4, kTol);
  EXPECT_NEAR(p.notes[3].onset_quarters, 5, kTol);
  EXPECT_NEAR(p.notes[3].release_s, 4.0, kTol);  // 8 quarters at 0.5 s
  EXPECT_NEAR(p.notes[3].duration_quarters, 3, kTol);
}

TEST(ReaderTiming, ChordMembersShareTheOnset) {
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + Note("C4", 2) + Note("G4", 2, "", "<chord/>") +
                                  Note("E4", 2, "", "<chord/>") + Note("D4", 2))));
  ASSERT_EQ(p.notes.size(), 4u);
  // Sorted by onset then pitch.
  EXPECT_EQ(p.notes[0].pitch, 60);
  EXPECT_EQ(p.notes[1].pitch, 64);
  EXPECT_EQ(p.notes[2].pitch, 67);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(p.notes[i].onset_s, 0, kTol);
  EXPECT_NEAR(p.notes[3].onset_s, 1.0, kTol);
}

TEST(ReaderTiming, BackupAndForwardWithTwoVoices) {
  const Performance p = Read(Score(Measure("1", Divisions(2) + Note("E5", 4, "<voice>1</voice>") +
                                                    Note("F5", 4, "<voice>1</voice>") + Backup(8) +
                                                    Forward(2) + Note("C4", 2, "<voice>2</voice>") +
                                                    Rest(2) + Note("D4", 2, "<voice>2</voice>"))));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_EQ(p.notes[0].pitch, 76);
  EXPECT_NEAR(p.notes[0].onset_s, 0, kTol);
  EXPECT_EQ(p.notes[1].pitch, 60);
  EXPECT_NEAR(p.notes[1].onset_quarters, 1, kTol);
  EXPECT_EQ(p.notes[1].voice, 2);
  EXPECT_EQ(p.notes[2].pitch, 77);
  EXPECT_NEAR(p.notes[2].onset_quarters, 2, kTol);
  EXPECT_EQ(p.notes[3].pitch, 62);
  EXPECT_NEAR(p.notes[3].onset_quarters, 3, kTol);
  EXPECT_NEAR(p.duration_s, 2.0, kTol);
}

TEST(ReaderTiming, TripletsTakeTheTimeOfTwo) {
  const std::string tm =
      "<time-modification><actual-notes>3</actual-notes><normal-notes>2</normal-notes>"
      "</time-modification>";
  const Performance p =
      Read(Score(Measure("1", Divisions(3) + Note("C4", 2, tm) + Note("D4", 2, tm) +
                                  Note("E4", 2, tm) + Note("F4", 3))));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_NEAR(p.notes[1].onset_s, 1.0 / 3, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 2.0 / 3, kTol);
  EXPECT_NEAR(p.notes[3].onset_s, 1.0, kTol);
}

TEST(ReaderTiming, DurationsRoundedToDivisionsTakeTheirTypesLength) {
  // A septuplet of 32nds in an eighth at 240 divisions: the exporter wrote 17 (of 17.14) for
  // each; within 3/480 of a quarter the type wins (as MuseScore), so the next note starts at
  // exactly half a quarter (0.25 s at 120), not at 119/240.
  const std::string septuplet =
      "<type>32nd</type><time-modification><actual-notes>7"
      "</actual-notes><normal-notes>4</normal-notes>"
      "</time-modification>";
  std::string body = Divisions(240);
  for (int i = 0; i < 7; ++i)
    body += Note("C5", 17, septuplet);
  // A double-dotted 64th of a quintuplet is 21 divisions; 16 is no rounding and stays.
  const std::string quintuplet =
      "<type>64th</type><dot/><dot/><time-modification>"
      "<actual-notes>5</actual-notes><normal-notes>4</normal-notes>"
      "</time-modification>";
  body += Note("D5", 16, quintuplet) + Note("E5", 240);
  const Performance p = Read(Score(Measure("1", body)));
  ASSERT_EQ(p.notes.size(), 9u);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5 / 7 / 2, kTol);
  EXPECT_NEAR(p.notes[7].onset_s, 0.25, kTol);
  EXPECT_NEAR(p.notes[8].onset_s, 0.25 + 16.0 / 240 / 2, kTol);
  EXPECT_TRUE(p.warnings.empty());
}

TEST(ReaderTiming, TiesMergeIntoOnePress) {
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + Note("C4", 2) +
                                  Note("G4", 2,
                                       "<tie type=\"start\"/><notations><tied type=\"start\"/>"
                                       "</notations>")) +
                 Measure("2", Note("G4", 1, "<tie type=\"stop\"/><tie type=\"start\"/>") +
                                  Note("G4", 1, "<tie type=\"stop\"/>") + Note("G4", 2))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[1].pitch, 67);
  EXPECT_NEAR(p.notes[1].onset_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 3.0, kTol);
  EXPECT_NEAR(p.notes[1].duration_quarters, 4, kTol);
  EXPECT_EQ(p.notes[1].measure_number, "1");
  EXPECT_NEAR(p.notes[2].onset_s, 3.0, kTol);
  EXPECT_TRUE(p.warnings.empty());
}

TEST(ReaderTiming, TieWithoutStopEndsAtItsNoteAndWarns) {
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + Note("C4", 2, "<tie type=\"start\"/>") + Note("D4", 2))));
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_NEAR(p.notes[0].release_s, 1.0, kTol);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].message.find("never stops"), std::string::npos);
  EXPECT_EQ(p.warnings[0].where.file, "test.musicxml");
  EXPECT_GT(p.warnings[0].where.line, 0);
}

TEST(ReaderTiming, TieIntoAnotherVoiceAndIntoALaterChord) {
  // The tie starts in voice 1 and stops in voice 2; E4 is tied into a chord that comes after
  // a rest in its voice (a held arpeggio): both are one press each.
  const Performance p = Read(Score(
      Measure("1", Divisions(1) + Note("C4", 1, "<voice>1</voice><tie type=\"start\"/>") +
                       Note("E4", 1, "<voice>1</voice><tie type=\"start\"/>") + testing::Rest(1) +
                       Note("E4", 1, "<voice>1</voice><tie type=\"stop\"/>") + Backup(3) +
                       Note("C4", 1, "<voice>2</voice><tie type=\"stop\"/>"))));
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[0].pitch, 60);
  EXPECT_NEAR(p.notes[0].release_s, 1.0, kTol);
  EXPECT_EQ(p.notes[1].pitch, 64);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 2.0, kTol);
}

TEST(ReaderTiming, OneKeyIsOnePressAtATime) {
  // A unison of two voices is one press (the longer); a key struck again while held is
  // released at the new onset.
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + Note("C4", 4, "<voice>1</voice>") + Backup(4) +
                             Note("C4", 1, "<voice>2</voice>") + Note("G4", 1, "<voice>2</voice>") +
                             Note("C4", 2, "<voice>2</voice>"))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[0].pitch, 60);
  EXPECT_NEAR(p.notes[0].release_s, 1.0, kTol);
  EXPECT_EQ(p.notes[1].pitch, 67);
  EXPECT_EQ(p.notes[2].pitch, 60);
  EXPECT_NEAR(p.notes[2].onset_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 2.0, kTol);
}

TEST(ReaderTiming, TieWithAMissingStopStillTiesTheNextNote) {
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + Note("C4", 2, "<tie type=\"start\"/>") + Note("C4", 2))));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NEAR(p.notes[0].release_s, 2.0, kTol);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].message.find("stop"), std::string::npos);
}

TEST(ReaderTiming, SoundTempoChangeMidPiece) {
  // 60 bpm for measure 1 (4 s), then 240 bpm (0.25 s a quarter).
  const Performance p = Read(Score(Measure("1", Divisions(1) + Tempo(60) + Note("C4", 4)) +
                                   Measure("2", Note("D4", 2) + Tempo(240) + Note("E4", 2))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_NEAR(p.notes[1].onset_s, 4.0, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 6.0, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 6.0, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 6.5, kTol);
  ASSERT_EQ(p.tempo_map.size(), 2u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 60);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].onset_s, 0);
  EXPECT_DOUBLE_EQ(p.tempo_map[1].bpm, 240);
  EXPECT_NEAR(p.tempo_map[1].onset_s, 6.0, kTol);
  EXPECT_NEAR(p.tempo_map[1].onset_quarters, 6.0, kTol);
}

TEST(ReaderTiming, AbsurdTemposAreIgnoredWithAWarning) {
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + Tempo(0) + Note("C4", 1) + Tempo(1e9) + Note("D4", 1))));
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 120);
  EXPECT_NEAR(p.notes[1].release_s, 1.0, kTol);
  EXPECT_EQ(p.warnings.size(), 2u);
}

TEST(ReaderTiming, MetronomeWithDottedBeatUnit) {
  // Dotted quarter = 40: 60 quarters per minute.
  const std::string metronome =
      "<direction><direction-type><metronome><beat-unit>quarter</beat-unit><beat-unit-dot/>"
      "<per-minute>40</per-minute></metronome></direction-type></direction>";
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + metronome + Note("C4", 3) + Note("D4", 3))));
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_NEAR(p.tempo_map[0].bpm, 60, kTol);
  EXPECT_NEAR(p.notes[1].onset_s, 3.0, kTol);
}

TEST(ReaderTiming, MetronomeHalfNoteAndSoundTempoWins) {
  const std::string both =
      "<direction><direction-type><metronome><beat-unit>half</beat-unit>"
      "<per-minute>50</per-minute></metronome></direction-type><sound tempo=\"90\"/></direction>";
  const std::string half =
      "<direction><direction-type><metronome><beat-unit>half</beat-unit>"
      "<per-minute>50</per-minute></metronome></direction-type></direction>";
  EXPECT_NEAR(Read(Score(Measure("1", Divisions(1) + both + Note("C4", 1)))).tempo_map[0].bpm, 90,
              kTol);
  EXPECT_NEAR(Read(Score(Measure("1", Divisions(1) + half + Note("C4", 1)))).tempo_map[0].bpm, 100,
              kTol);
}

TEST(ReaderTiming, PickupMeasureIsNotPadded) {
  const std::string time = "<time><beats>4</beats><beat-type>4</beat-type></time>";
  const Performance p =
      Read(Score(Measure("0", Divisions(1, time) + Note("G4", 1), " implicit=\"yes\"") +
                 Measure("1", Note("C5", 4))));
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5, kTol);
  EXPECT_EQ(p.notes[1].measure, 1);
  EXPECT_EQ(p.notes[0].measure_number, "0");
}

TEST(ReaderTiming, RestsAndUnpitchedNotesMakeNoPress) {
  const Performance p = Read(Score(Measure(
      "1", Divisions(1) + Rest(1) +
               "<note><unpitched><display-step>C</display-step><display-octave>4</display-octave>"
               "</unpitched><duration>1</duration></note>" +
               Note("C4", 1))));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NEAR(p.notes[0].onset_s, 1.0, kTol);
}

TEST(ReaderTiming, PitchAlterAndRange) {
  const Performance p = Read(Score(
      Measure("1", Divisions(1) + Note("F#4", 1) + Note("Bb3", 1) + Note("C9", 1) +
                       "<note><pitch><step>D</step><alter>0.5</alter><octave>4</octave></pitch>"
                       "<duration>1</duration></note>" +
                       Note("C10", 1) + Note("E4", 1))));
  // C9 is kept (with a warning: no such key); C10 is no MIDI note at all and is dropped.
  ASSERT_EQ(p.notes.size(), 5u);
  EXPECT_EQ(p.notes[0].pitch, 66);
  EXPECT_EQ(p.notes[1].pitch, 58);
  EXPECT_EQ(p.notes[2].pitch, 120);
  EXPECT_EQ(p.notes[3].pitch, 62);  // a quarter tone rounds toward the natural note
  EXPECT_EQ(p.notes[4].pitch, 64);
  EXPECT_DOUBLE_EQ(p.notes[4].onset_s, 2.5);
  ASSERT_EQ(p.warnings.size(), 3u);
  EXPECT_NE(p.warnings[2].message.find("not a MIDI note"), std::string::npos);
}

TEST(ReaderTiming, VelocityFromDynamics) {
  const Performance p = Read(Score(Measure(
      "1", Divisions(1) + Note("C4", 1) +
               "<direction><direction-type><dynamics><p/></dynamics></direction-type></direction>" +
               Note("D4", 1) +
               "<direction><direction-type><dynamics><f/></dynamics></direction-type>"
               "<sound dynamics=\"50\"/></direction>" +
               Note("E4", 1))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[0].velocity, 80);
  EXPECT_EQ(p.notes[1].velocity, 49);
  EXPECT_EQ(p.notes[2].velocity, 45);  // 50 % of 90
}

}  // namespace
}  // namespace ph::scores
