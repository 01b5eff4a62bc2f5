// Unfolding repeats, endings and jumps: the measures a performer plays, in order.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/scores/reader_test_util.h"

namespace ph::scores {
namespace {

using testing::Divisions;
using testing::Measure;
using testing::Note;
using testing::Read;
using testing::Score;

// One whole note a measure (pitch 60 + measure index), so the measure order can be read off
// the notes; `marks` are extra elements of each measure (barlines, sounds).
std::string Piece(const std::vector<std::string>& marks) {
  std::string body;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const std::string pitch = std::string(1, "CDEFGAB"[i % 7]) + std::to_string(4 + i / 7);
    body += Measure(std::to_string(i + 1),
                    (i == 0 ? Divisions(1) : std::string()) + marks[i] + Note(pitch, 4));
  }
  return Score(body);
}

// The measure numbers of the notes, in order.
std::string Order(const Performance& p) {
  std::string s;
  for (const auto& n : p.notes)
    s += (s.empty() ? "" : " ") + n.measure_number;
  return s;
}

const std::string kForward = "<barline location=\"left\"><repeat direction=\"forward\"/></barline>";
const std::string kBackward =
    "<barline location=\"right\"><repeat direction=\"backward\"/></barline>";
std::string Ending(const std::string& numbers, const std::string& stop = "stop",
                   bool backward = false) {
  return "<barline location=\"left\"><ending number=\"" + numbers +
         "\" type=\"start\"/></barline><barline location=\"right\"><ending number=\"" + numbers +
         "\" type=\"" + stop + "\"/>" + (backward ? "<repeat direction=\"backward\"/>" : "") +
         "</barline>";
}
std::string Sound(const std::string& attrs) {
  return "<direction><direction-type><words>x</words></direction-type><sound " + attrs +
         "/></direction>";
}

TEST(ReaderRepeats, SimpleRepeatAndAsWritten) {
  const std::string xml = Piece({"", kForward, kBackward, ""});
  EXPECT_EQ(Order(Read(xml)), "1 2 3 2 3 4");
  ReadOptions o;
  o.unfold_repeats = false;
  const Performance p = Read(xml, o);
  EXPECT_EQ(Order(p), "1 2 3 4");
  EXPECT_DOUBLE_EQ(p.duration_s, 8.0);
  const Performance unfolded = Read(xml);
  EXPECT_DOUBLE_EQ(unfolded.duration_s, 12.0);
  // The performed index counts every measure played.
  EXPECT_EQ(unfolded.notes[3].measure, 3);
  EXPECT_DOUBLE_EQ(unfolded.notes[3].onset_s, 6.0);
}

TEST(ReaderRepeats, FirstAndSecondEndings) {
  const std::string xml =
      Piece({kForward, "", Ending("1", "stop", true), Ending("2", "discontinue"), ""});
  EXPECT_EQ(Order(Read(xml)), "1 2 3 1 2 4 5");
  ReadOptions o;
  o.unfold_repeats = false;
  EXPECT_EQ(Order(Read(xml, o)), "1 2 3 4 5");
}

TEST(ReaderRepeats, EndingForTwoPassesAndTimes) {
  const std::string back3 =
      "<barline location=\"right\"><repeat direction=\"backward\" times=\"3\"/></barline>";
  EXPECT_EQ(Order(Read(Piece({"", "", back3}))), "1 2 3 1 2 3 1 2 3");
  // Ending "1, 2" without times: played twice, then the third ending.
  EXPECT_EQ(Order(Read(Piece({"", Ending("1, 2", "stop", true), Ending("3")}))), "1 2 1 2 1 3");
}

TEST(ReaderRepeats, NestedRepeatInsideAnEnding) {
  EXPECT_EQ(Order(Read(Piece({"", Ending("1", "stop", false) + kForward + kBackward, ""}))),
            "1 2 2 3");
}

TEST(ReaderRepeats, BackwardRepeatWithoutForwardGoesToTheLatestForwardOrTheStart) {
  // As MuseScore 3 plays them: a second :| with no |: of its own goes back to the start, not
  // to the measure after the first :|.
  EXPECT_EQ(Order(Read(Piece({"", kBackward, "", kBackward, ""}))), "1 2 1 2 3 4 1 2 3 4 5");
  // ... and to the latest |: before it, even one an earlier :| went back to.
  EXPECT_EQ(Order(Read(Piece({"", kForward, kBackward, "", kBackward, ""}))),
            "1 2 3 2 3 4 5 2 3 4 5 6");
  EXPECT_EQ(Order(Read(Piece({"", kBackward, kForward, kBackward, ""}))), "1 2 1 2 3 4 3 4 5");
}

TEST(ReaderRepeats, HugeTimesIsCappedWithAWarning) {
  const std::string back =
      "<barline location=\"right\"><repeat direction=\"backward\" times=\"1000000\"/></barline>";
  const Performance p = Read(Piece({back}));
  EXPECT_EQ(p.notes.size(), 64u);
  ASSERT_FALSE(p.warnings.empty());
  EXPECT_NE(p.warnings[0].message.find("capped at 64"), std::string::npos);
  const std::string hundred_million =
      "<barline location=\"right\"><repeat direction=\"backward\" times=\"100000000\"/>"
      "</barline>";
  const Performance q = Read(Piece({hundred_million}));
  EXPECT_EQ(q.notes.size(), 64u);
  ASSERT_EQ(q.warnings.size(), 1u);
  EXPECT_NE(q.warnings[0].message.find("capped at 64"), std::string::npos);
}

TEST(ReaderRepeats, UnfoldingPast100TimesTheScoreIsAnError) {
  // A repeat played 64 times nested in an ending of another played 63 times: 4158 measures
  // from 3 written ones.
  std::string numbers;
  for (int i = 1; i <= 63; ++i)
    numbers += (i > 1 ? ", " : "") + std::to_string(i);
  const std::string ending_start = "<barline location=\"left\"><ending number=\"" + numbers +
                                   "\" type=\"start\"/><repeat direction=\"forward\"/></barline>";
  const std::string inner_end =
      "<barline location=\"right\"><repeat direction=\"backward\" times=\"64\"/></barline>";
  const std::string outer_end = "<barline location=\"right\"><ending number=\"" + numbers +
                                "\" type=\"stop\"/><repeat direction=\"backward\" "
                                "times=\"64\"/></barline>";
  const std::string xml = Piece({kForward, ending_start + inner_end, outer_end});
  try {
    Read(xml);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("100 times"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.musicxml:"), std::string::npos) << e.what();
  }
  ReadOptions o;
  o.unfold_repeats = false;
  EXPECT_EQ(Read(xml, o).notes.size(), 3u);
}

TEST(ReaderRepeats, DaCapoAlFine) {
  // 1 2(Fine) 3(D.C.): 1 2 3 1 2; the repeat of 1-2 is not taken after the jump.
  EXPECT_EQ(Order(Read(Piece({"", Sound("fine=\"yes\""), Sound("dacapo=\"yes\"")}))), "1 2 3 1 2");
  EXPECT_EQ(
      Order(Read(Piece({kForward, kBackward + Sound("fine=\"yes\""), Sound("dacapo=\"yes\"")}))),
      "1 2 1 2 3 1 2");
}

TEST(ReaderRepeats, DalSegnoAlCoda) {
  // 1 2(segno) 3(To Coda) 4(D.S.) 5(Coda) 6: 1 2 3 4 2 3 5 6.
  const Performance p = Read(Piece({"", Sound("segno=\"s1\""), Sound("tocoda=\"c1\""),
                                    Sound("dalsegno=\"s1\""), Sound("coda=\"c1\""), ""}));
  EXPECT_EQ(Order(p), "1 2 3 4 2 3 5 6");
  EXPECT_DOUBLE_EQ(p.duration_s, 16.0);
}

TEST(ReaderRepeats, DalSegnoAlFineAndJumpsAreTakenOnce) {
  // 1 2(segno) 3(Fine) 4(D.S.): 1 2 3 4 2 3.
  EXPECT_EQ(Order(Read(
                Piece({"", Sound("segno=\"s\""), Sound("fine=\"yes\""), Sound("dalsegno=\"s\"")}))),
            "1 2 3 4 2 3");
  // Two D.C. marks: each jump is taken once, the second after the first's jump.
  EXPECT_EQ(Order(Read(Piece({"", Sound("dacapo=\"yes\""), Sound("dacapo=\"yes\"")}))),
            "1 2 1 2 3 1 2 3");
}

TEST(ReaderRepeats, JumpToAMissingSegnoIsIgnored) {
  const Performance p = Read(Piece({"", Sound("dalsegno=\"nowhere\""), ""}));
  EXPECT_EQ(Order(p), "1 2 3");
  ASSERT_EQ(p.warnings.size(), 1u);
}

TEST(ReaderRepeats, EveryPartFollowsTheFirstPartsOrder) {
  const std::string p1 = Measure("1", Divisions(1) + Note("C5", 4)) +
                         Measure("2", Note("D5", 4) + kBackward) + Measure("3", Note("E5", 4));
  const std::string p2 = Measure("1", Divisions(1) + Note("C3", 4)) + Measure("2", Note("D3", 4)) +
                         Measure("3", Note("E3", 4));
  const Performance p = Read(Score(std::vector<std::string>{p1, p2}));
  ASSERT_EQ(p.notes.size(), 10u);
  EXPECT_EQ(p.notes[6].pitch, 50);  // D3 in the repeat, at 6 s
  EXPECT_DOUBLE_EQ(p.notes[6].onset_s, 6.0);
  EXPECT_EQ(p.notes[6].hand, Hand::kLeft);
}

}  // namespace
}  // namespace ph::scores
