// The MIDI writer: round trips through the tests' own Standard MIDI File reader.
#include "scores/midi_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "scores/reader.h"
#include "tests/scores/midi_file.h"
#include "tests/test_util.h"

namespace ph::scores {
namespace {

using testing::MidiFile;
using testing::ReadMidiFile;

Note MakeNote(int pitch, double onset_s, double release_s, Hand hand, int velocity) {
  Note n;
  n.pitch = pitch;
  n.onset_s = onset_s;
  n.release_s = release_s;
  n.hand = hand;
  n.velocity = velocity;
  return n;
}

// Every note of `p` appears once in `midi`, on the hand's track, within 1 ms.
void ExpectSameNotes(const Performance& p, const MidiFile& midi) {
  ASSERT_EQ(midi.notes.size(), p.notes.size());
  std::vector<bool> used(midi.notes.size());
  for (const Note& n : p.notes) {
    bool found = false;
    for (size_t i = 0; i < midi.notes.size() && !found; ++i) {
      const testing::MidiNote& m = midi.notes[i];
      if (used[i] || m.pitch != n.pitch || std::abs(m.onset_s - n.onset_s) > 1e-3) continue;
      used[i] = found = true;
      EXPECT_NEAR(m.release_s, n.release_s, 1e-3) << n.ToString();
      EXPECT_EQ(m.velocity, n.velocity) << n.ToString();
      EXPECT_EQ(m.track, n.hand == Hand::kRight ? 1 : 2) << n.ToString();
      EXPECT_EQ(m.channel, n.hand == Hand::kRight ? 0 : 1) << n.ToString();
    }
    EXPECT_TRUE(found) << "no MIDI note within 1 ms of " << n.ToString();
  }
}

TEST(MidiWriter, TempoChangesKeepEveryOnsetAndReleaseWithinAMillisecond) {
  Performance p;
  p.title = "tempo test";
  // 120 bpm, a slow 25 bpm from an onset that is not on a beat, then a fast 240 bpm.
  p.tempo_map = {{0, 0, 120}, {1.2345, 2.469, 25}, {4.0001, 3.62, 240}};
  p.notes = {MakeNote(60, 0, 0.4999, Hand::kRight, 80), MakeNote(48, 0.1, 1.3, Hand::kLeft, 33),
             MakeNote(64, 1.2345, 2.0, Hand::kRight, 127),
             // Struck again at its release: a note off and a note on at one tick.
             MakeNote(64, 2.0, 3.7777, Hand::kRight, 1), MakeNote(36, 3.3333, 4.1, Hand::kLeft, 90),
             MakeNote(72, 4.0001, 4.0123, Hand::kRight, 64),
             MakeNote(108, 9.87654, 10.5, Hand::kRight, 100)};
  const MidiFile midi = ReadMidiFile(MidiFileBytes(p), "tempo test");
  EXPECT_EQ(midi.format, 1);
  EXPECT_EQ(midi.track_count, 3);
  // 25 bpm is 2.4 s a quarter: a tick of at most 0.5 ms needs 4800 ticks a quarter.
  EXPECT_GE(midi.ticks_per_quarter, 4800);
  ASSERT_EQ(midi.tempo_map.size(), 3u);
  EXPECT_DOUBLE_EQ(midi.tempo_map[0].us_per_quarter, 500000);
  EXPECT_DOUBLE_EQ(midi.tempo_map[1].us_per_quarter, 2400000);
  EXPECT_DOUBLE_EQ(midi.tempo_map[2].us_per_quarter, 250000);
  EXPECT_NEAR(midi.tempo_map[1].onset_s, 1.2345, 1e-3);
  EXPECT_NEAR(midi.tempo_map[2].onset_s, 4.0001, 1e-3);
  ExpectSameNotes(p, midi);
}

TEST(MidiWriter, EmptyPerformanceIsAValidFileWithThreeTracks) {
  Performance p;
  p.tempo_map = {{0, 0, 90}};
  const MidiFile midi = ReadMidiFile(MidiFileBytes(p), "empty");
  EXPECT_EQ(midi.track_count, 3);
  EXPECT_TRUE(midi.notes.empty());
  EXPECT_EQ(midi.ticks_per_quarter, 1334);  // 666667 us a quarter / 500 us, rounded up
}

TEST(MidiWriter, BundledScoresRoundTripThroughTheFile) {
  for (const char* name : {"fur_elise", "k545_opening", "chord_progression"}) {
    SCOPED_TRACE(name);
    const Performance p = ReadPerformance(testing::SourceDir() / "scores/library" /
                                          (std::string(name) + ".musicxml"));
    ASSERT_FALSE(p.notes.empty());
    const auto path = std::filesystem::path(::testing::TempDir()) / (std::string(name) + ".mid");
    WriteMidiFile(path, p);
    const MidiFile midi = ReadMidiFile(path);
    ExpectSameNotes(p, midi);
    std::filesystem::remove(path);
  }
}

TEST(MidiWriter, UnwritableFolderIsAnError) {
  Performance p;
  p.tempo_map = {{0, 0, 120}};
  EXPECT_THROW(WriteMidiFile("/nonexistent-folder/x.mid", p), Error);
}

}  // namespace
}  // namespace ph::scores
