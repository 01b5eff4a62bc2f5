// Tempo and dynamics placement: the tempo after a jump back, several marks at one position,
// and a direction's <offset>.
#include <gtest/gtest.h>

#include <string>

#include "scores/reader.h"
#include "tests/scores/reader_test_util.h"

namespace ph::scores {
namespace {

using testing::Divisions;
using testing::Measure;
using testing::Note;
using testing::Read;
using testing::Score;
using testing::Tempo;

constexpr double kTol = 1e-9;

const std::string kForward = "<barline location=\"left\"><repeat direction=\"forward\"/></barline>";
const std::string kBackward =
    "<barline location=\"right\"><repeat direction=\"backward\"/></barline>";

std::string Sound(const std::string& attrs) {
  return "<direction><direction-type><words>x</words></direction-type><sound " + attrs +
         "/></direction>";
}

TEST(ReaderTempo, DaCapoResumesAtTheStartingTempo) {
  // 1 (Fine) at the default 120, 2 at 60 then D.C.: 1 again at 120, not 60.
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + Note("C4", 4) + Sound("fine=\"yes\"")) +
                 Measure("2", Tempo(60) + Note("D4", 4) + Sound("dacapo=\"yes\""))));
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_NEAR(p.notes[1].onset_s, 2.0, kTol);
  EXPECT_NEAR(p.notes[2].onset_s, 6.0, kTol);
  EXPECT_NEAR(p.notes[2].release_s, 8.0, kTol);
  EXPECT_NEAR(p.duration_s, 8.0, kTol);
}

TEST(ReaderTempo, ARepeatToTheFirstMeasureResumesAtTheStartingTempo) {
  // |: 1 (120) 2 (60) :| 3: 1 2 1 2 3 = 2 + 4 + 2 + 4 + 4 s.
  const Performance p = Read(Score(Measure("1", kForward + Divisions(1) + Note("C4", 4)) +
                                   Measure("2", Tempo(60) + Note("D4", 4) + kBackward) +
                                   Measure("3", Note("E4", 4))));
  ASSERT_EQ(p.notes.size(), 5u);
  EXPECT_NEAR(p.notes[2].onset_s, 6.0, kTol);
  EXPECT_NEAR(p.notes[3].onset_s, 8.0, kTol);
  EXPECT_NEAR(p.notes[4].onset_s, 12.0, kTol);
  EXPECT_NEAR(p.duration_s, 16.0, kTol);
  // A mark in the middle of the repeated measure: 1 is C (half, 120) D (half, 60) = 3 s.
  const Performance mid = Read(Score(Measure(
      "1", kForward + Divisions(1) + Note("C4", 2) + Tempo(60) + Note("D4", 2) + kBackward)));
  ASSERT_EQ(mid.notes.size(), 4u);
  EXPECT_NEAR(mid.notes[2].onset_s, 3.0, kTol);
  EXPECT_NEAR(mid.notes[3].onset_s, 4.0, kTol);
  EXPECT_NEAR(mid.duration_s, 6.0, kTol);
}

TEST(ReaderTempo, AJumpToAMeasureWithoutAMarkKeepsTheLastTempo) {
  // 1 (120) |: 2 3 (60) :| 4: the jump back to 2 stays at 60, as MuseScore plays it;
  // 1 2 3 2 3 4 = 2 + 2 + 4 + 4 + 4 + 4 s.
  const Performance p = Read(
      Score(Measure("1", Divisions(1) + Note("C4", 4)) + Measure("2", kForward + Note("D4", 4)) +
            Measure("3", Tempo(60) + Note("E4", 4) + kBackward) + Measure("4", Note("F4", 4))));
  ASSERT_EQ(p.notes.size(), 6u);
  EXPECT_NEAR(p.notes[3].onset_s, 8.0, kTol);
  EXPECT_NEAR(p.notes[4].onset_s, 12.0, kTol);
  EXPECT_NEAR(p.notes[5].onset_s, 16.0, kTol);
  EXPECT_NEAR(p.duration_s, 20.0, kTol);
  // With a mark on the target's first beat, that mark is played again.
  const Performance marked = Read(Score(Measure("1", Divisions(1) + Note("C4", 4)) +
                                        Measure("2", kForward + Tempo(120) + Note("D4", 4)) +
                                        Measure("3", Tempo(60) + Note("E4", 4) + kBackward) +
                                        Measure("4", Note("F4", 4))));
  ASSERT_EQ(marked.notes.size(), 6u);
  EXPECT_NEAR(marked.notes[3].onset_s, 8.0, kTol);
  EXPECT_NEAR(marked.notes[4].onset_s, 10.0, kTol);
  EXPECT_NEAR(marked.duration_s, 18.0, kTol);
}

TEST(ReaderTempo, AtOnePositionTheLastMarkWins) {
  const Performance p =
      Read(Score(Measure("1", Divisions(1) + Tempo(120) + Tempo(60) + Note("C4", 4)) +
                 Measure("2", Note("D4", 4))));
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_NEAR(p.notes[1].onset_s, 4.0, kTol);
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 60);
  // Across parts, the last part's (MuseScore 3 reads the parts in order).
  const Performance parts = Read(Score(
      {Measure("1", Divisions(1) + Tempo(120) + Note("C4", 4)) + Measure("2", Note("D4", 4)),
       Measure("1", Divisions(1) + Tempo(60) + Note("C3", 4)) + Measure("2", Note("D3", 4))}));
  ASSERT_EQ(parts.notes.size(), 4u);
  EXPECT_NEAR(parts.notes[3].onset_s, 4.0, kTol);
}

std::string Offset(const std::string& value, bool sound) {
  return std::string("<offset") + (sound ? " sound=\"yes\"" : "") + ">" + value + "</offset>";
}
std::string FourQuarters() {
  return Note("C4", 1) + Note("D4", 1) + Note("E4", 1) + Note("F4", 1);
}

TEST(ReaderTempo, OffsetMovesTheSoundOnlyWithSoundYes) {
  const auto tempo_at = [](const std::string& offset) {
    return Read(
        Score(Measure("1", Divisions(1) +
                               "<direction><direction-type><words>Lento</words>"
                               "</direction-type>" +
                               offset + "<sound tempo=\"60\"/></direction>" + FourQuarters())));
  };
  // sound="yes": 60 from beat 3; C D at 120, E F at 60.
  const Performance moved = tempo_at(Offset("2", true));
  ASSERT_EQ(moved.notes.size(), 4u);
  EXPECT_NEAR(moved.notes[1].onset_s, 0.5, kTol);
  EXPECT_NEAR(moved.notes[2].onset_s, 1.0, kTol);
  EXPECT_NEAR(moved.notes[3].onset_s, 2.0, kTol);
  // Without it the offset only moves the printed mark: 60 from the start.
  const Performance visual = tempo_at(Offset("2", false));
  EXPECT_NEAR(visual.notes[1].onset_s, 1.0, kTol);
  EXPECT_NEAR(visual.notes[3].onset_s, 3.0, kTol);
  // An offset past the measure's end takes effect at its end.
  const Performance past = Read(Score(
      Measure("1", Divisions(1) +
                       "<direction><direction-type><words>Lento</words></direction-type>" +
                       Offset("10", true) + "<sound tempo=\"60\"/></direction>" + FourQuarters()) +
      Measure("2", Note("G4", 4))));
  ASSERT_EQ(past.notes.size(), 5u);
  EXPECT_NEAR(past.notes[3].onset_s, 1.5, kTol);
  EXPECT_NEAR(past.notes[4].onset_s, 2.0, kTol);
  EXPECT_NEAR(past.duration_s, 6.0, kTol);
}

TEST(ReaderTempo, OffsetMovesDynamicsWithSoundYes) {
  const auto read = [](bool sound) {
    return Read(Score(Measure("1", Divisions(1) +
                                       "<direction><direction-type><dynamics><p/></dynamics>"
                                       "</direction-type>" +
                                       Offset("2", sound) + "<sound dynamics=\"40\"/></direction>" +
                                       FourQuarters())));
  };
  const Performance moved = read(true);
  ASSERT_EQ(moved.notes.size(), 4u);
  EXPECT_EQ(moved.notes[1].velocity, 80);  // the default, before the mark
  EXPECT_EQ(moved.notes[2].velocity, 36);  // 40% of 90
  const Performance visual = read(false);
  EXPECT_EQ(visual.notes[0].velocity, 36);
}

}  // namespace
}  // namespace ph::scores
