// Tests of the fingering fallback on performances built by hand: scales, chords, anchors.
#include "solver/fingering.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tests/solver/fingering_test_util.h"

namespace ph::solver {
namespace {

using scores::Hand;
using testing::AddNote;
using testing::Fingers;
using testing::SortNotes;

// A deterministic pseudo-random sequence (no global state).
struct Lcg {
  std::uint64_t state;
  int Next(int n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  }
};

scores::Performance Scale(const std::vector<int>& pitches, Hand hand, double step_s = 0.25) {
  scores::Performance p;
  for (std::size_t i = 0; i < pitches.size(); ++i)
    AddNote(p, pitches[i], step_s * static_cast<double>(i), step_s, hand);
  return p;
}

const std::vector<int> kCMajorUp = {60, 62, 64, 65, 67, 69, 71, 72};

TEST(FingeringTest, CMajorScaleRightHandUp) {
  scores::Performance p = Scale(kCMajorUp, Hand::kRight);
  const auto sources = AssignFingering(p);
  EXPECT_EQ(Fingers(p, Hand::kRight), (std::vector<int>{1, 2, 3, 1, 2, 3, 4, 5}));
  for (FingerSource s : sources)
    EXPECT_EQ(s, FingerSource::kChosen);
}

TEST(FingeringTest, CMajorScaleRightHandDown) {
  scores::Performance p = Scale({72, 71, 69, 67, 65, 64, 62, 60}, Hand::kRight);
  AssignFingering(p);
  EXPECT_EQ(Fingers(p, Hand::kRight), (std::vector<int>{5, 4, 3, 2, 1, 3, 2, 1}));
}

TEST(FingeringTest, CMajorScaleLeftHandUp) {
  scores::Performance p = Scale({48, 50, 52, 53, 55, 57, 59, 60}, Hand::kLeft);
  AssignFingering(p);
  EXPECT_EQ(Fingers(p, Hand::kLeft), (std::vector<int>{5, 4, 3, 2, 1, 3, 2, 1}));
}

TEST(FingeringTest, FiveNoteChordsInPitchOrder) {
  scores::Performance p;
  for (int pitch : {60, 62, 64, 65, 67})
    AddNote(p, pitch, 0, 1, Hand::kRight);
  for (int pitch : {48, 50, 52, 53, 55})
    AddNote(p, pitch, 0, 1, Hand::kLeft);
  SortNotes(p);
  AssignFingering(p);
  EXPECT_EQ(Fingers(p, Hand::kRight), (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(Fingers(p, Hand::kLeft), (std::vector<int>{5, 4, 3, 2, 1}));
}

TEST(FingeringTest, AnchorsAreKeptAndEveryFingerIsValid) {
  Lcg rng{7};
  scores::Performance p;
  double t = 0;
  for (int i = 0; i < 400; ++i) {
    const Hand hand = rng.Next(2) ? Hand::kRight : Hand::kLeft;
    const int base = hand == Hand::kRight ? 60 : 43;
    const int size = 1 + rng.Next(3);
    for (int k = 0; k < size; ++k) {
      std::optional<int> finger;
      if (rng.Next(4) == 0) finger = 1 + rng.Next(5);
      AddNote(p, base + rng.Next(20), t, 0.1 + 0.1 * rng.Next(3), hand, finger);
    }
    t += 0.05 + 0.1 * rng.Next(4);
  }
  SortNotes(p);
  std::vector<std::optional<int>> given;
  for (const auto& n : p.notes)
    given.push_back(n.finger);
  const auto sources = AssignFingering(p);
  ASSERT_EQ(sources.size(), p.notes.size());
  int anchors = 0;
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    ASSERT_TRUE(p.notes[i].finger.has_value());
    EXPECT_GE(*p.notes[i].finger, 1);
    EXPECT_LE(*p.notes[i].finger, 5);
    if (given[i]) {
      ++anchors;
      EXPECT_EQ(sources[i], FingerSource::kGiven);
      EXPECT_EQ(*p.notes[i].finger, *given[i]);
    } else {
      EXPECT_EQ(sources[i], FingerSource::kChosen);
    }
  }
  EXPECT_GT(anchors, 50);
}

TEST(FingeringTest, AnAnchorSteersItsNeighbours) {
  // With the thumb given on F, the scale continues 1 2 3 4 5 from F: C D E get 1 2 3.
  scores::Performance p = Scale(kCMajorUp, Hand::kRight);
  p.notes[3].finger = 1;
  p.notes[7].finger = 4;  // and an unusual 4 on the top C is kept, with 3 on B
  AssignFingering(p);
  const std::vector<int> f = Fingers(p, Hand::kRight);
  EXPECT_EQ(f[3], 1);
  EXPECT_EQ(f[7], 4);
  EXPECT_EQ(f[6], 3);
}

TEST(FingeringTest, NoFingerOnTwoKeysAtOnce) {
  Lcg rng{11};
  scores::Performance p;
  double t = 0;
  // At most two keys struck together and each held at most into the next slice: never more
  // than four keys down, which one hand can always hold with distinct fingers.
  for (int i = 0; i < 300; ++i) {
    const int size = 1 + rng.Next(2);
    const int root = 55 + rng.Next(12);
    std::vector<int> chord;
    for (int k = 0; k < size; ++k)
      chord.push_back(root + 2 * k + rng.Next(2));
    // Some notes are held over the next slice (a held bass under moving notes).
    for (int pitch : chord)
      AddNote(p, pitch, t, rng.Next(3) == 0 ? 0.45 : 0.2, Hand::kRight);
    t += 0.25;
  }
  // And a five-note chord under which nothing moves, then a held bass under a melody.
  for (int pitch : {60, 62, 64, 65, 67})
    AddNote(p, pitch, t, 0.5, Hand::kRight);
  t += 0.5;
  AddNote(p, 48, t, 2.0, Hand::kRight);
  for (int k = 0; k < 8; ++k)
    AddNote(p, 52 + k, t + 0.25 * k, 0.25, Hand::kRight);
  SortNotes(p);
  AssignFingering(p);
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    for (std::size_t j = i + 1; j < p.notes.size(); ++j) {
      const auto& a = p.notes[i];
      const auto& b = p.notes[j];
      if (b.onset_s >= a.release_s) continue;  // not sounding together
      if (a.pitch == b.pitch) continue;
      EXPECT_NE(*a.finger, *b.finger)
          << "at " << b.onset_s << " s: " << a.ToString() << " / " << b.ToString();
    }
  }
}

TEST(FingeringTest, RepeatedNotesChangeFingersWhenFast) {
  scores::Performance fast;
  scores::Performance slow;
  for (int i = 0; i < 4; ++i) {
    AddNote(fast, 64, 0.1 * i, 0.08);
    AddNote(slow, 64, 1.0 * i, 0.9);
  }
  AssignFingering(fast);
  AssignFingering(slow);
  const auto f = Fingers(fast, Hand::kRight);
  for (std::size_t i = 1; i < f.size(); ++i)
    EXPECT_NE(f[i], f[i - 1]);
  const auto s = Fingers(slow, Hand::kRight);
  for (std::size_t i = 1; i < s.size(); ++i)
    EXPECT_EQ(s[i], s[0]);
}

TEST(FingeringTest, ThumbAvoidsBlackKeys) {
  // D E F# G A: the thumb never lands on F#.
  scores::Performance p = Scale({62, 64, 66, 67, 69, 71, 73, 74}, Hand::kRight);
  AssignFingering(p);
  const auto f = Fingers(p, Hand::kRight);
  EXPECT_NE(f[2], 1);
  EXPECT_NE(f[6], 1);
}

TEST(FingeringTest, MoreThanFiveKeysAtOnceStillGetFingers) {
  scores::Performance p;
  for (int k = 0; k < 10; ++k)
    AddNote(p, 48 + 2 * k, 0, 1.0, Hand::kRight);
  for (int k = 0; k < 4; ++k)
    AddNote(p, 72 + k, 0.5 + 0.1 * k, 0.1, Hand::kRight);
  SortNotes(p);
  AssignFingering(p);
  std::vector<int> low, high;  // the chord's lower five and upper five keys
  for (const auto& n : p.notes) {
    ASSERT_TRUE(n.finger >= 1 && n.finger <= 5);
    if (n.onset_s == 0) (n.pitch < 58 ? low : high).push_back(*n.finger);
  }
  EXPECT_EQ(low, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(high, (std::vector<int>{1, 2, 3, 4, 5}));
}

TEST(FingeringTest, EmptyAndOffKeyboardNotesAreFine) {
  scores::Performance empty;
  EXPECT_TRUE(AssignFingering(empty).empty());
  scores::Performance p;
  AddNote(p, 12, 0, 0.5, Hand::kLeft);        // below A0
  AddNote(p, 120, 0, 0.5, Hand::kRight);      // above C8
  AddNote(p, 60, 0.5, 0.5, Hand::kRight, 9);  // an invalid given finger is replaced
  AssignFingering(p);
  for (const auto& n : p.notes)
    EXPECT_TRUE(n.finger >= 1 && n.finger <= 5);
}

}  // namespace
}  // namespace ph::solver
