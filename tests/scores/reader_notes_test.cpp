// The reader's per-note facts: hands, fingering, grace notes, titles, velocities.
#include <gtest/gtest.h>

#include "scores/reader.h"
#include "tests/scores/reader_test_util.h"

namespace ph::scores {
namespace {

using testing::Backup;
using testing::Divisions;
using testing::Measure;
using testing::Note;
using testing::Read;
using testing::Score;

constexpr double kTol = 1e-9;

std::string Fingering(const std::string& inner) {
  return "<notations><technical>" + inner + "</technical></notations>";
}

TEST(ReaderHands, TwoStavesGiveStaffOneToTheRightHand) {
  const std::string staves = "<staves>2</staves>";
  const Performance p = Read(Score(Measure(
      "1", Divisions(1, staves) + Note("E5", 2, "<staff>1</staff>") +
               Note("G5", 2, "<staff>1</staff>") + Backup(4) + Note("C3", 2, "<staff>2</staff>") +
               // Crosses to the upper staff: the right hand plays it.
               Note("C4", 2, "<staff>1</staff>"))));
  ASSERT_EQ(p.parts.size(), 1u);
  EXPECT_EQ(p.parts[0].staves, 2);
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_EQ(p.notes[0].pitch, 48);
  EXPECT_EQ(p.notes[0].hand, Hand::kLeft);
  EXPECT_EQ(p.notes[0].staff, 2);
  EXPECT_EQ(p.notes[1].hand, Hand::kRight);
  EXPECT_EQ(p.notes[2].pitch, 60);
  EXPECT_EQ(p.notes[2].hand, Hand::kRight);
  EXPECT_EQ(p.CountNotes(Hand::kLeft), 1);
  EXPECT_EQ(p.CountNotes(Hand::kRight), 3);
}

TEST(ReaderHands, TwoSingleStaffPartsAndOverrides) {
  const std::string xml = Score(std::vector<std::string>{
      Measure("1", Divisions(1) + Note("C5", 1)),
      Measure("1", Divisions(1, "<clef><sign>G</sign><line>2</line></clef>") + Note("C3", 1))});
  const Performance p = Read(xml);
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[0].pitch, 48);
  EXPECT_EQ(p.notes[0].hand, Hand::kLeft);  // second part, whatever its clef
  EXPECT_EQ(p.notes[0].part, 1);
  EXPECT_EQ(p.notes[1].hand, Hand::kRight);
  ReadOptions o;
  o.hands = ReadOptions::HandAssignment::kSwapped;
  EXPECT_EQ(Read(xml, o).notes[0].hand, Hand::kRight);
  o.hands = ReadOptions::HandAssignment::kAllLeft;
  EXPECT_EQ(Read(xml, o).CountNotes(Hand::kLeft), 2);
  o.hands = ReadOptions::HandAssignment::kAllRight;
  EXPECT_EQ(Read(xml, o).CountNotes(Hand::kRight), 2);
}

TEST(ReaderHands, ThreePartsFollowTheirClefs) {
  const std::string bass = "<clef><sign>F</sign><line>4</line></clef>";
  const Performance p = Read(Score(std::vector<std::string>{
      Measure("1", Divisions(1) + Note("C5", 1)), Measure("1", Divisions(1, bass) + Note("C3", 1)),
      Measure("1", Divisions(1, bass) + Note("C2", 1))}));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[0].hand, Hand::kLeft);
  EXPECT_EQ(p.notes[1].hand, Hand::kLeft);
  EXPECT_EQ(p.notes[2].hand, Hand::kRight);
}

TEST(ReaderFingering, RulesForOneNote) {
  const Performance p = Read(Score(Measure(
      "1", Divisions(1) + Note("C4", 1, Fingering("<fingering>3</fingering>")) +
               // Substitution written as text: the finger that presses is the first.
               Note("D4", 1, Fingering("<fingering>3-1</fingering>")) +
               // Substitution as a second element.
               Note("E4", 1,
                    Fingering("<fingering>2</fingering>"
                              "<fingering substitution=\"yes\">4</fingering>")) +
               // Several fingerings: the first.
               Note("F4", 1, Fingering("<fingering>5</fingering><fingering>4</fingering>")) +
               // Out of range: dropped with a warning each.
               Note("G4", 1, Fingering("<fingering>0</fingering>")) +
               Note("A4", 1, Fingering("<fingering>something</fingering>")) + Note("B4", 1))));
  ASSERT_EQ(p.notes.size(), 7u);
  EXPECT_EQ(p.notes[0].finger, 3);
  EXPECT_EQ(p.notes[1].finger, 3);
  EXPECT_EQ(p.notes[2].finger, 2);
  EXPECT_EQ(p.notes[3].finger, 5);
  EXPECT_FALSE(p.notes[4].finger.has_value());
  EXPECT_FALSE(p.notes[5].finger.has_value());
  EXPECT_FALSE(p.notes[6].finger.has_value());
  EXPECT_EQ(p.CountFingered(), 4);
  ASSERT_EQ(p.warnings.size(), 2u);
  EXPECT_NE(p.warnings[0].message.find("\"0\""), std::string::npos);
  EXPECT_NE(p.warnings[0].message.find("pitch 67"), std::string::npos);
  EXPECT_EQ(p.warnings[0].where.line, p.notes[4].where.line);
  EXPECT_NE(p.warnings[1].message.find("something"), std::string::npos);
}

TEST(ReaderFingering, FrameNoteFingeringIsNotAPianoFinger) {
  const std::string frame =
      "<harmony><root><root-step>C</root-step></root><kind>major</kind><frame>"
      "<frame-strings>6</frame-strings><frame-frets>4</frame-frets><frame-note><string>5"
      "</string><fret>3</fret><fingering>3</fingering></frame-note></frame></harmony>";
  const Performance p = Read(Score(Measure("1", Divisions(1) + frame + Note("C4", 1))));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_FALSE(p.notes[0].finger.has_value());
}

TEST(ReaderFingering, TiedNoteKeepsTheFirstNotesFinger) {
  const Performance p = Read(Score(Measure(
      "1", Divisions(1) +
               Note("C4", 1, "<tie type=\"start\"/>" + Fingering("<fingering>2</fingering>")) +
               Note("C4", 1, "<tie type=\"stop\"/>" + Fingering("<fingering>4</fingering>")))));
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_EQ(p.notes[0].finger, 2);
}

TEST(ReaderGrace, AcciaccaturaStealsFromThePrincipalOnTheBeat) {
  // 60 bpm: the principal quarter lasts 1 s; the slashed eighth grace 0.065 s from the beat.
  const Performance p = Read(Score(Measure(
      "1", Divisions(1) + testing::Tempo(60) + Note("C4", 1) +
               Note("D5", 0, "<type>eighth</type>", "<grace slash=\"yes\"/>") + Note("C5", 1))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_TRUE(p.notes[1].grace);
  EXPECT_EQ(p.notes[1].pitch, 74);
  EXPECT_NEAR(p.notes[1].onset_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 1.065, kTol);
  EXPECT_EQ(p.notes[2].pitch, 72);
  EXPECT_NEAR(p.notes[2].onset_s, 1.065, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 2.0, kTol);
}

TEST(ReaderGrace, AppoggiaturasShareHalfOfThePrincipal) {
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + testing::Tempo(60) + Note("E5", 0, "", "<grace/>") +
                                  Note("D5", 0, "", "<grace/>") + Note("C5", 2))));
  ASSERT_EQ(p.notes.size(), 3u);
  // Half of 2 s, shared by two grace notes.
  EXPECT_NEAR(p.notes[0].onset_s, 0, kTol);
  EXPECT_EQ(p.notes[0].pitch, 76);
  EXPECT_NEAR(p.notes[0].release_s, 0.5, kTol);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 2.0, kTol);
}

TEST(ReaderGrace, GraceDurationOptionAndCap) {
  ReadOptions o;
  o.grace_duration_s = 0.4;
  // Three slashed grace notes would take 1.2 s; the cap is half the 1 s principal.
  const std::string g = "<grace slash=\"yes\"/><type>eighth</type>";
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + testing::Tempo(60) + Note("C4", 0, "", g) +
                                  Note("D4", 0, "", g) + Note("E4", 0, "", g) + Note("F4", 1))),
           o);
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5 / 3, kTol);
  EXPECT_NEAR(p.notes[3].onset_s, 0.5, kTol);
}

TEST(ReaderGrace, AfterGracesTakeTheEndOfTheirNote) {
  // Two grace notes at the end of the measure follow the half note: together half of it.
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + testing::Tempo(60) + Note("C4", 2) +
                                  Note("D4", 0, "", "<grace/>") + Note("E4", 0, "", "<grace/>"))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_NEAR(p.notes[0].release_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[1].onset_s, 1.0, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 1.5, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 1.5, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 2.0, kTol);
}

TEST(ReaderGrace, BeforeAndAfterShareHalfOfTheChord) {
  // One grace before and one after a 2 s note: each takes a quarter of it (MuseScore's
  // weights nb/(nb+na) and na/(nb+na) of one half). A grace before a rest follows the chord.
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + testing::Tempo(60) + Note("D4", 0, "", "<grace/>") +
                             Note("C4", 2) + Note("E4", 0, "", "<grace/>") + testing::Rest(1))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[0].pitch, 62);
  EXPECT_NEAR(p.notes[0].release_s, 0.5, kTol);
  EXPECT_EQ(p.notes[1].pitch, 60);
  EXPECT_NEAR(p.notes[1].onset_s, 0.5, kTol);
  EXPECT_NEAR(p.notes[1].release_s, 1.5, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 1.5, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 2.0, kTol);
}

TEST(ReaderHeader, TitleFallbacks) {
  const std::string body = Measure("1", Divisions(1) + Note("C4", 1));
  EXPECT_EQ(Read(Score(body,
                       "<work><work-title>Op. 1</work-title></work>"
                       "<movement-title>Mvt</movement-title>"))
                .title,
            "Op. 1");
  EXPECT_EQ(Read(Score(body,
                       "<work><work-title> </work-title></work>"
                       "<movement-title>Mvt</movement-title>"))
                .title,
            "Mvt");
  EXPECT_EQ(Read(Score(body,
                       "<credit page=\"1\"><credit-type>title</credit-type>"
                       "<credit-words>Credit Title</credit-words></credit>"))
                .title,
            "Credit Title");
  EXPECT_EQ(Read(Score(body)).title, "test");
}

TEST(ReaderHeader, NoteLocationIsItsElement) {
  const std::string xml = Score(Measure("1", Divisions(1) + Note("C4", 1)));
  const Performance p = Read(xml);
  ASSERT_EQ(p.notes.size(), 1u);
  // Find "<note>" in the text by hand: line and column of its '<'.
  const std::size_t at = xml.find("<note>");
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (xml[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  EXPECT_EQ(p.notes[0].where.file, "test.musicxml");
  EXPECT_EQ(p.notes[0].where.line, line);
  EXPECT_EQ(p.notes[0].where.column, static_cast<int>(at - line_start) + 1);
}

}  // namespace
}  // namespace ph::scores

namespace ph::scores {
namespace {

TEST(ReaderPitch, TransposingPartsSoundWhereTheyShouldAndCueNotesSound) {
  // A B-flat trumpet: written D5 sounds C5; an octave-change of -1 lowers it further.
  const std::string trumpet =
      "<transpose><diatonic>-1</diatonic><chromatic>-2</chromatic></transpose>";
  const std::string bass_clarinet =
      "<transpose><chromatic>-2</chromatic><octave-change>-1"
      "</octave-change></transpose>";
  EXPECT_EQ(testing::Read(testing::Score(testing::Measure(
                              "1", testing::Divisions(1, trumpet) + testing::Note("D5", 1))))
                .notes[0]
                .pitch,
            72);
  EXPECT_EQ(testing::Read(testing::Score(testing::Measure(
                              "1", testing::Divisions(1, bass_clarinet) + testing::Note("D5", 1))))
                .notes[0]
                .pitch,
            60);
  const Performance p = testing::Read(testing::Score(testing::Measure(
      "1", testing::Divisions(1) + testing::Note("C4", 1, "", "<cue/>") + testing::Note("D4", 1))));
  // A cue-sized note (a piano's small notes, e.g. a cadenza) is played like any other.
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[0].pitch, 60);
  EXPECT_DOUBLE_EQ(p.notes[1].onset_s, 0.5);
}

TEST(ReaderMeasures, LengthIsTheFurthestAnyPartReaches) {
  // Part 2's first measure is longer (an overfull measure): part 1's second measure waits.
  const Performance p = testing::Read(testing::Score(std::vector<std::string>{
      testing::Measure("1", testing::Divisions(1) + testing::Note("C5", 2)) +
          testing::Measure("2", testing::Note("D5", 1)),
      testing::Measure("1", testing::Divisions(1) + testing::Note("C3", 3)) +
          testing::Measure("2", testing::Note("D3", 1))}));
  ASSERT_EQ(p.notes.size(), 4u);
  EXPECT_DOUBLE_EQ(p.notes[2].onset_s, 1.5);
  EXPECT_DOUBLE_EQ(p.notes[3].onset_s, 1.5);
  // An empty measure still takes its time signature's length.
  const std::string time = "<time><beats>3</beats><beat-type>4</beat-type></time>";
  const Performance q = testing::Read(
      testing::Score(testing::Measure("1", testing::Divisions(1, time) + testing::Note("C4", 3)) +
                     testing::Measure("2", "") + testing::Measure("3", testing::Note("D4", 1))));
  ASSERT_EQ(q.notes.size(), 2u);
  EXPECT_DOUBLE_EQ(q.notes[1].onset_s, 3.0);
}

}  // namespace
}  // namespace ph::scores

namespace ph::scores {
namespace {

TEST(ReaderFingering, ChordFingeringsStackedOnOneNoteAreSpread) {
  const auto fingering = [](const std::string& inner) {
    return "<notations><technical>" + inner + "</technical></notations>";
  };
  // Listed without default-y: bottom to top in document order. The chord is written top down.
  const std::string listed = testing::Score(testing::Measure(
      "1", testing::Divisions(1) +
               testing::Note("G4", 1,
                             fingering("<fingering>1</fingering><fingering>3</fingering>"
                                       "<fingering>5</fingering>")) +
               testing::Note("E4", 1, "", "<chord/>") + testing::Note("C4", 1, "", "<chord/>")));
  const Performance p = testing::Read(listed);
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_EQ(p.notes[0].finger, 1);  // C4
  EXPECT_EQ(p.notes[1].finger, 3);  // E4
  EXPECT_EQ(p.notes[2].finger, 5);  // G4
  ReadOptions keep_first;
  keep_first.spread_chord_fingerings = false;
  const Performance q = testing::Read(listed, keep_first);
  EXPECT_FALSE(q.notes[0].finger.has_value());
  EXPECT_EQ(q.notes[2].finger, 1);
  // With default-y the placement decides the order.
  const Performance r = testing::Read(testing::Score(testing::Measure(
      "1", testing::Divisions(1) +
               testing::Note("C4", 1,
                             fingering("<fingering default-y=\"30\">4</fingering>"
                                       "<fingering default-y=\"10\">1</fingering>")) +
               testing::Note("A4", 1, "", "<chord/>"))));
  EXPECT_EQ(r.notes[0].finger, 1);
  EXPECT_EQ(r.notes[1].finger, 4);
  // A count that does not match the chord keeps the first on its note only.
  const Performance s = testing::Read(testing::Score(testing::Measure(
      "1", testing::Divisions(1) +
               testing::Note("C4", 1,
                             fingering("<fingering>2</fingering><fingering>1</fingering>"
                                       "<fingering>3</fingering>")) +
               testing::Note("A4", 1, "", "<chord/>"))));
  EXPECT_EQ(s.notes[0].finger, 2);
  EXPECT_FALSE(s.notes[1].finger.has_value());
}

}  // namespace
}  // namespace ph::scores
