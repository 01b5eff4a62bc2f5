// The bundled scores of scores/library/: they read cleanly, are fully and plausibly fingered,
// play what was written, and agree with independent encodings of the same bars in the corpus.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "scores/reader.h"
#include "tests/test_util.h"

namespace ph::scores {
namespace {

const std::vector<std::string> kLibrary = {"fur_elise", "k545_opening", "c_major_scale",
                                           "chord_progression", "thumb_under"};

std::filesystem::path LibraryDir() {
  return ::ph::testing::SourceDir() / "scores" / "library";
}

Performance ReadLibrary(const std::string& name, bool unfold_repeats = true) {
  ReadOptions options;
  options.unfold_repeats = unfold_repeats;
  return ReadPerformance(LibraryDir() / (name + ".musicxml"), options);
}

std::vector<Note> NotesOf(const Performance& p, Hand hand) {
  std::vector<Note> out;
  for (const Note& n : p.notes) {
    if (n.hand == hand) out.push_back(n);
  }
  return out;
}

// A note as the score writes it, in integer ticks of a quarter so that sets compare exactly.
constexpr double kTicksPerQuarter = 480;
using Event = std::tuple<long long, int, Hand, long long>;  // onset, pitch, hand, duration

long long Ticks(double quarters) {
  const double t = quarters * kTicksPerQuarter;
  EXPECT_NEAR(t, std::round(t), 1e-6) << quarters << " quarters is not on the tick grid";
  return std::llround(t);
}

Event EventOf(const Note& n, double shift_quarters = 0) {
  return {Ticks(n.onset_quarters + shift_quarters), n.pitch, n.hand, Ticks(n.duration_quarters)};
}

int MeasureNumber(const Note& n) {
  return std::atoi(n.measure_number.c_str());
}

// The notes of measures [first, last] by their written number, as sorted events.
std::vector<Event> Bars(const Performance& p, int first, int last) {
  std::vector<Event> out;
  for (const Note& n : p.notes) {
    const int m = MeasureNumber(n);
    if (m >= first && m <= last) out.push_back(EventOf(n));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string ToString(const Event& e) {
  return "onset " + std::to_string(std::get<0>(e) / kTicksPerQuarter) + " q, pitch " +
         std::to_string(std::get<1>(e)) + ", " + ToString(std::get<2>(e)) + " hand, " +
         std::to_string(std::get<3>(e) / kTicksPerQuarter) + " q";
}

// Fails with the events found in only one of the two sorted lists.
void ExpectSameEvents(const std::vector<Event>& ours, const std::vector<Event>& theirs) {
  std::vector<Event> only_ours, only_theirs;
  std::set_difference(ours.begin(), ours.end(), theirs.begin(), theirs.end(),
                      std::back_inserter(only_ours));
  std::set_difference(theirs.begin(), theirs.end(), ours.begin(), ours.end(),
                      std::back_inserter(only_theirs));
  for (const Event& e : only_ours)
    ADD_FAILURE() << "only in ours: " << ToString(e);
  for (const Event& e : only_theirs)
    ADD_FAILURE() << "only in theirs: " << ToString(e);
  EXPECT_EQ(ours.size(), theirs.size());
}

TEST(Library, EveryScoreReadsCleanlyFullyFingeredWithBothHands) {
  for (const std::string& name : kLibrary) {
    for (bool unfold : {true, false}) {
      SCOPED_TRACE(name + (unfold ? " unfolded" : " as written"));
      const Performance p = ReadLibrary(name, unfold);
      for (const Warning& w : p.warnings)
        ADD_FAILURE() << w.ToString();
      EXPECT_FALSE(p.title.empty());
      EXPECT_GT(p.CountNotes(Hand::kRight), 0);
      EXPECT_GT(p.CountNotes(Hand::kLeft), 0);
      EXPECT_EQ(p.CountFingered(), static_cast<int>(p.notes.size()));
      for (const Note& n : p.notes) {
        ASSERT_TRUE(n.finger.has_value()) << n.ToString();
        EXPECT_TRUE(*n.finger >= 1 && *n.finger <= 5) << n.ToString();
        EXPECT_EQ(n.staff, n.hand == Hand::kRight ? 1 : 2) << n.ToString();
        EXPECT_FALSE(n.grace) << n.ToString();
      }
    }
  }
}

TEST(Library, ReadmeNamesEveryBundledScore) {
  const std::string readme = ::ph::testing::ReadFile(LibraryDir() / "README.md");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(LibraryDir())) {
    if (e.path().extension() != ".musicxml") continue;
    ++files;
    const std::string stem = e.path().stem().string();
    EXPECT_NE(readme.find("`" + e.path().filename().string() + "`"), std::string::npos) << stem;
    EXPECT_NE(std::find(kLibrary.begin(), kLibrary.end(), stem), kLibrary.end()) << stem;
  }
  EXPECT_EQ(files, static_cast<int>(kLibrary.size()));
}

// Für Elise at eighth = 132, i.e. 66 quarters a minute: a 3/8 bar is 1.5 quarters, the pickup
// half a quarter, so bar b (b >= 1, as written) starts at 0.5 + 1.5 (b - 1) quarters.
constexpr double kFurEliseQuarterS = 60.0 / 66.0;

TEST(Library, FurEliseAsWritten) {
  const Performance p = ReadLibrary("fur_elise", false);
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 66);
  // Per bar, right hand: pickup 2, bars 1-8 (6 4 4 4 6 4 4 3), bars 9-15 (4 4 4 4 3 3 4),
  // bars 16-23 (6 4 4 4 6 4 4, and the closing chord 3); left hand 18 + 21 + 18.
  EXPECT_EQ(p.CountNotes(Hand::kRight), 98);
  EXPECT_EQ(p.CountNotes(Hand::kLeft), 57);
  const std::vector<Note> rh = NotesOf(p, Hand::kRight), lh = NotesOf(p, Hand::kLeft);
  EXPECT_EQ(rh.front().pitch, 76);  // E5 of the pickup, fifth finger
  EXPECT_EQ(rh.front().finger, 5);
  EXPECT_DOUBLE_EQ(rh.front().onset_s, 0);
  EXPECT_EQ(rh[1].pitch, 75);  // D#5, a sixteenth later
  EXPECT_NEAR(rh[1].onset_s, 0.25 * kFurEliseQuarterS, 1e-9);
  // The left hand enters on A2 at bar 2: 0.5 + 1.5 = 2 quarters.
  EXPECT_EQ(lh.front().pitch, 45);
  EXPECT_NEAR(lh.front().onset_s, 2 * kFurEliseQuarterS, 1e-9);
  EXPECT_EQ(lh.front().measure_number, "2");
  // The closing A minor chord of bar 23, at 0.5 + 1.5 * 22 = 33.5 quarters, a dotted quarter.
  const std::vector<Note> last(rh.end() - 3, rh.end());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(last[i].pitch, (std::vector<int>{69, 72, 76})[i]);
    EXPECT_EQ(last[i].finger, (std::vector<int>{1, 3, 5})[i]);
    EXPECT_NEAR(last[i].onset_s, 33.5 * kFurEliseQuarterS, 1e-9);
    EXPECT_DOUBLE_EQ(last[i].duration_quarters, 1.5);
    EXPECT_EQ(last[i].measure_number, "23");
  }
  EXPECT_EQ(lh.back().pitch, 57);  // A3, on the third sixteenth
  EXPECT_NEAR(lh.back().onset_s, 34 * kFurEliseQuarterS, 1e-9);
  // pp throughout: <sound dynamics="40">, 40 % of the forte velocity 90.
  for (const Note& n : p.notes)
    EXPECT_EQ(n.velocity, 36) << n.ToString();
}

TEST(Library, FurEliseUnfoldedPlaysTheASectionTwice) {
  const Performance written = ReadLibrary("fur_elise", false);
  const Performance played = ReadLibrary("fur_elise", true);
  EXPECT_EQ(played.CountNotes(Hand::kRight), 98 + 32);
  EXPECT_EQ(played.CountNotes(Hand::kLeft), 57 + 15);
  // Pickup, bars 1-8 (1st ending), bars 1-7 again (8 bars = 12 quarters later), then the 2nd
  // ending and the rest, 7 bars = 10.5 quarters later than written.
  std::vector<Event> expected;
  for (const Note& n : written.notes) {
    const int m = MeasureNumber(n);
    if (m <= 8) expected.push_back(EventOf(n));
    if (m >= 1 && m <= 7) expected.push_back(EventOf(n, 12));
    if (m >= 9) expected.push_back(EventOf(n, 10.5));
  }
  std::sort(expected.begin(), expected.end());
  std::vector<Event> got;
  for (const Note& n : played.notes)
    got.push_back(EventOf(n));
  std::sort(got.begin(), got.end());
  ExpectSameEvents(got, expected);
  // 31 bars performed: the closing chord is in the last, at 44 quarters = exactly 40 s.
  const Note top = NotesOf(played, Hand::kRight).back();
  EXPECT_EQ(top.pitch, 76);
  EXPECT_EQ(top.measure, 30);
  EXPECT_EQ(top.measure_number, "23");
  EXPECT_NEAR(top.onset_s, 40.0, 1e-9);
  EXPECT_GE(played.duration_s, 45.5 * kFurEliseQuarterS - 1e-9);
}

TEST(Library, K545OpeningAsWritten) {
  const Performance p = ReadLibrary("k545_opening");
  ASSERT_EQ(p.tempo_map.size(), 1u);
  EXPECT_DOUBLE_EQ(p.tempo_map[0].bpm, 132);
  // Right hand 3 4 3 5, six scale bars of 15 15 15 15 15 16, then 8 and 5; left hand four
  // Alberti bars of 8, then 3 4 4 4 2 4 16 3.
  EXPECT_EQ(p.CountNotes(Hand::kRight), 119);
  EXPECT_EQ(p.CountNotes(Hand::kLeft), 72);
  const std::vector<Note> rh = NotesOf(p, Hand::kRight), lh = NotesOf(p, Hand::kLeft);
  EXPECT_EQ(rh.front().pitch, 72);  // C5, thumb, a half note
  EXPECT_EQ(rh.front().finger, 1);
  EXPECT_DOUBLE_EQ(rh.front().duration_quarters, 2);
  EXPECT_EQ(lh.front().pitch, 60);  // C4 of the Alberti bass, fifth finger
  EXPECT_EQ(lh.front().finger, 5);
  EXPECT_DOUBLE_EQ(lh.front().onset_s, 0);
  EXPECT_NEAR(lh[1].onset_s, 0.5 * 60.0 / 132, 1e-9);
  // The half cadence: G4 and G2 on beat 3 of bar 12, 44 + 2 = 46 quarters.
  EXPECT_EQ(rh.back().pitch, 67);
  EXPECT_EQ(lh.back().pitch, 43);
  EXPECT_NEAR(rh.back().onset_s, 46 * 60.0 / 132, 1e-9);
  EXPECT_NEAR(lh.back().onset_s, 46 * 60.0 / 132, 1e-9);
  EXPECT_EQ(lh.back().measure_number, "12");
  // p at bar 1, f at bar 11.
  EXPECT_EQ(rh.front().velocity, 54);
  EXPECT_GT(rh.back().velocity, 100);
}

TEST(Library, StudiesAsWritten) {
  // The scale: hands an octave apart, note for note, 29 eighths and a closing half note.
  const Performance scale = ReadLibrary("c_major_scale");
  const std::vector<Note> rh = NotesOf(scale, Hand::kRight), lh = NotesOf(scale, Hand::kLeft);
  ASSERT_EQ(rh.size(), 29u);
  ASSERT_EQ(lh.size(), 29u);
  const int kWhite[] = {0, 2, 4, 5, 7, 9, 11};
  for (std::size_t i = 0; i < rh.size(); ++i) {
    const std::size_t degree = i <= 14 ? i : 28 - i;  // up two octaves, then down
    EXPECT_EQ(rh[i].pitch, 60 + 12 * static_cast<int>(degree / 7) + kWhite[degree % 7]) << i;
    EXPECT_EQ(lh[i].pitch, rh[i].pitch - 12) << i;
    EXPECT_DOUBLE_EQ(lh[i].onset_s, rh[i].onset_s) << i;
    EXPECT_NEAR(rh[i].onset_s, 0.5 * static_cast<double>(i) * 60.0 / 88, 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(rh.back().duration_quarters, 2);

  // I-IV-V7-I, one whole-note chord a bar at quarter = 60: a chord every 4 s.
  const Performance chords = ReadLibrary("chord_progression");
  const std::vector<std::vector<int>> kRight = {
      {60, 64, 67, 72}, {60, 65, 69, 72}, {59, 62, 65, 67}, {60, 64, 67, 72}};
  const std::vector<std::vector<int>> kLeft = {
      {48, 52, 55}, {41, 45, 48}, {43, 47, 50, 53}, {48, 52, 55}};
  for (int bar = 0; bar < 4; ++bar) {
    std::vector<int> right, left;
    for (const Note& n : chords.notes) {
      if (n.measure != bar) continue;
      EXPECT_DOUBLE_EQ(n.onset_s, 4.0 * bar) << n.ToString();
      EXPECT_DOUBLE_EQ(n.duration_quarters, 4) << n.ToString();
      (n.hand == Hand::kRight ? right : left).push_back(n.pitch);
    }
    EXPECT_EQ(right, kRight[static_cast<std::size_t>(bar)]) << "bar " << bar + 1;
    EXPECT_EQ(left, kLeft[static_cast<std::size_t>(bar)]) << "bar " << bar + 1;
  }

  // Thumb under: 8 + 7 + 8 + 5 right-hand notes over 2 + 4 + 2 + 3 held left-hand ones; the
  // last C4 comes after 28 eighths, 14 quarters at 80 a minute = 10.5 s.
  const Performance study = ReadLibrary("thumb_under");
  EXPECT_EQ(study.CountNotes(Hand::kRight), 28);
  EXPECT_EQ(study.CountNotes(Hand::kLeft), 11);
  const std::vector<Note> study_rh = NotesOf(study, Hand::kRight);
  EXPECT_EQ(study_rh.back().pitch, 60);
  EXPECT_NEAR(study_rh.back().onset_s, 10.5, 1e-9);
}

// Against the corpus, both read as written so that bar numbers line up. The corpus Für Elise
// (two one-staff parts, tempo 130) numbers its pickup 0 and writes the 1st and 2nd endings as
// bars 8 and 9, as ours does; bar 23 there is the 1st ending of the B section's repeat, where
// ours closes on the A minor chord, so only its left hand is compared. No other exception:
// in bars 0-22 the corpus agrees with the standard text (Breitkopf & Härtel, 1888) note for note.
TEST(Library, FurEliseAgreesWithTheCorpus) {
  PH_REQUIRE_CORPUS();
  ReadOptions options;
  options.unfold_repeats = false;
  const Performance theirs = ReadPerformance(
      ::ph::testing::CorpusDir() / "BeiwenLiu-MusicAlgorithms" / "FurElise.xml", options);
  const Performance ours = ReadLibrary("fur_elise", false);
  EXPECT_DOUBLE_EQ(theirs.tempo_map[0].bpm, 130);
  // All but the 6 notes of bar 23.
  EXPECT_EQ(Bars(ours, 0, 22).size(), 149u);
  ExpectSameEvents(Bars(ours, 0, 22), Bars(theirs, 0, 22));
  std::vector<std::pair<long long, int>> our_lh, their_lh;
  for (const Event& e : Bars(ours, 23, 23)) {
    if (std::get<2>(e) == Hand::kLeft) our_lh.emplace_back(std::get<0>(e), std::get<1>(e));
  }
  for (const Event& e : Bars(theirs, 23, 23)) {
    if (std::get<2>(e) == Hand::kLeft) their_lh.emplace_back(std::get<0>(e), std::get<1>(e));
  }
  EXPECT_EQ(our_lh, their_lh);
  EXPECT_EQ(our_lh.size(), 3u);
}

// The music21 export of K. 545 (two one-staff parts, tempo 132), bars 1-12: no exceptions.
TEST(Library, K545AgreesWithTheCorpus) {
  PH_REQUIRE_CORPUS();
  ReadOptions options;
  options.unfold_repeats = false;
  const Performance theirs = ReadPerformance(
      ::ph::testing::CorpusDir() / "pianoplayer" / "scores" / "mozart_sonfacile.xml", options);
  const Performance ours = ReadLibrary("k545_opening", false);
  EXPECT_DOUBLE_EQ(theirs.tempo_map[0].bpm, 132);
  const std::vector<Event> our_bars = Bars(ours, 1, 12);
  EXPECT_EQ(our_bars.size(), ours.notes.size());
  ExpectSameEvents(our_bars, Bars(theirs, 1, 12));
}

// The widest interval, in semitones, that fingers a and b of one adult hand cover at once: in a
// chord, or between two notes of a fast line where the hand opens without moving.
int MaxSpanSemitones(int a, int b) {
  static const std::map<std::pair<int, int>, int> kSpan = {
      {{1, 2}, 10}, {{1, 3}, 12}, {{1, 4}, 13}, {{1, 5}, 14}, {{2, 3}, 5},
      {{2, 4}, 8},  {{2, 5}, 12}, {{3, 4}, 5},  {{3, 5}, 8},  {{4, 5}, 6}};
  return kSpan.at({std::min(a, b), std::max(a, b)});
}

// A line is fast when its notes follow each other within this (a sixteenth at 66 bpm is 227
// ms); below it the hand cannot reposition between notes and must pass the thumb instead.
constexpr double kFastLineS = 0.3;
// No finger leaves a key and strikes another sooner than this (in a fast line it should not at
// all: a deliberate shift of position comes after a longer note or a rest).
constexpr double kSameFingerS = 0.1;
// A crossing wider than this is a leap of the whole hand, which needs at least kLeapS.
constexpr int kMaxCrossingSemitones = 5;
constexpr double kLeapS = 0.2;

// What a piano teacher would circle in red, one message per problem.
std::vector<std::string> FingeringProblems(const Performance& p, Hand hand) {
  std::vector<std::string> problems;
  auto complain = [&](const Note& n, const std::string& what) {
    problems.push_back(n.ToString() + ": " + what);
  };
  // Group the hand's notes into onsets: a chord is the notes struck together.
  std::vector<std::vector<Note>> onsets;
  for (const Note& n : NotesOf(p, hand)) {
    if (!n.finger) {
      complain(n, "no finger");
      continue;
    }
    if (onsets.empty() || std::abs(onsets.back().front().onset_s - n.onset_s) > 1e-9) {
      onsets.emplace_back();
    }
    onsets.back().push_back(n);
  }
  // Higher fingers sit higher on the keyboard for the right hand, lower for the left.
  const int side = hand == Hand::kRight ? 1 : -1;
  for (std::size_t i = 0; i < onsets.size(); ++i) {
    const std::vector<Note>& chord = onsets[i];  // sorted by pitch
    for (std::size_t k = 1; k < chord.size(); ++k) {
      const int a = *chord[k - 1].finger, b = *chord[k].finger;
      if (side * (b - a) <= 0)
        complain(chord[k], "chord fingers out of pitch order");
      else if (chord[k].pitch - chord[k - 1].pitch > MaxSpanSemitones(a, b))
        complain(chord[k], "chord stretch too wide for these fingers");
    }
    if (i == 0 || chord.size() != 1 || onsets[i - 1].size() != 1) continue;
    // Consecutive single notes.
    const Note& from = onsets[i - 1].front();
    const Note& to = chord.front();
    const double dt = to.onset_s - from.onset_s;
    const int step = to.pitch - from.pitch;
    const int a = *from.finger, b = *to.finger;
    if (step == 0) continue;
    if (dt >= kFastLineS) continue;
    if (a == b) {
      complain(to, dt < kSameFingerS ? "the same finger on another key at once"
                                     : "the same finger twice in a fast line");
      continue;
    }
    const bool natural = (step > 0) == (side * (b - a) > 0);
    if (natural) {
      if (std::abs(step) > MaxSpanSemitones(a, b)) complain(to, "stretch too wide in a fast line");
    } else if (std::abs(step) <= kMaxCrossingSemitones) {
      // Thumb under, or a finger over the thumb: only the thumb and the third or fourth.
      const int other = a == 1 ? b : b == 1 ? a : 0;
      if (other != 3 && other != 4) complain(to, "crossing without thumb and 3rd/4th finger");
    } else if (dt < kLeapS) {
      complain(to, "a leap of the hand faster than it can move");
    }
  }
  return problems;
}

TEST(Library, FingeringIsPlausible) {
  for (const std::string& name : kLibrary) {
    const Performance p = ReadLibrary(name);
    for (Hand hand : {Hand::kRight, Hand::kLeft}) {
      for (const std::string& problem : FingeringProblems(p, hand)) {
        ADD_FAILURE() << name << ": " << problem;
      }
    }
  }
}

// The checker itself: each rule fires on a small bad example and stays quiet on its good twin.
TEST(Library, FingeringCheckerCatchesBadFingering) {
  auto problems = [](std::vector<std::tuple<double, int, int>> notes, Hand hand) {
    Performance p;
    for (const auto& [onset_s, pitch, finger] : notes) {
      Note n;
      n.onset_s = onset_s;
      n.release_s = onset_s + 0.1;
      n.pitch = pitch;
      n.finger = finger;
      n.hand = hand;
      p.notes.push_back(n);
    }
    return FingeringProblems(p, hand).size();
  };
  // C-D-E-F thumb under after 3, and after 2 (wrong), at 0.2 s a note.
  EXPECT_EQ(problems({{0, 60, 1}, {0.2, 62, 2}, {0.4, 64, 3}, {0.6, 65, 1}}, Hand::kRight), 0u);
  EXPECT_EQ(problems({{0, 60, 1}, {0.2, 62, 2}, {0.4, 64, 2}, {0.6, 65, 1}}, Hand::kRight), 2u);
  // A chord C-E-G: 1-3-5 in the right hand, 5-3-1 in the left; reversed is wrong.
  EXPECT_EQ(problems({{0, 60, 1}, {0, 64, 3}, {0, 67, 5}}, Hand::kRight), 0u);
  EXPECT_EQ(problems({{0, 60, 5}, {0, 64, 3}, {0, 67, 1}}, Hand::kLeft), 0u);
  EXPECT_EQ(problems({{0, 60, 5}, {0, 64, 3}, {0, 67, 1}}, Hand::kRight), 2u);
  // An octave chord between fingers 1 and 2; a ninth, then a twelfth, for 1-5 in a fast line.
  EXPECT_EQ(problems({{0, 60, 1}, {0, 72, 2}}, Hand::kRight), 1u);
  EXPECT_EQ(problems({{0, 60, 1}, {0.2, 74, 5}}, Hand::kRight), 0u);
  EXPECT_EQ(problems({{0, 60, 1}, {0.2, 79, 5}}, Hand::kRight), 1u);
  // The same finger on two keys 50 ms apart, 200 ms apart, and 400 ms apart (a shift).
  EXPECT_EQ(problems({{0, 60, 2}, {0.05, 62, 2}}, Hand::kRight), 1u);
  EXPECT_EQ(problems({{0, 60, 2}, {0.2, 62, 2}}, Hand::kRight), 1u);
  EXPECT_EQ(problems({{0, 60, 2}, {0.4, 62, 2}}, Hand::kRight), 0u);
  // An octave leap of the left hand, thumb to little finger upwards, at 0.25 s and at 0.1 s.
  EXPECT_EQ(problems({{0, 52, 1}, {0.25, 64, 5}}, Hand::kLeft), 0u);
  EXPECT_EQ(problems({{0, 52, 1}, {0.1, 64, 5}}, Hand::kLeft), 1u);
}

}  // namespace
}  // namespace ph::scores
