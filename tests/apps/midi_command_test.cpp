// `pianohands midi`: the file it writes holds the score's notes as the motion plays them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "scores/reader.h"
#include "tests/scores/midi_file.h"
#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

int RunProgram(const std::string& args) {
  return std::system((std::string(PH_PIANOHANDS) + " " + args + " 2>/dev/null").c_str());
}

TEST(MidiCommand, FurEliseHasEveryOnsetVelocityAndHandAndNoLaterRelease) {
  const fs::path score = testing::SourceDir() / "scores/library/fur_elise.musicxml";
  const fs::path out = fs::path(::testing::TempDir()) / "midi_command_test.mid";
  fs::remove(out);
  ASSERT_EQ(RunProgram("midi " + score.string() + " -o " + out.string()), 0);
  const testing::MidiFile midi = testing::ReadMidiFile(out);
  const scores::Performance p = scores::ReadPerformance(score);
  EXPECT_EQ(midi.format, 1);
  EXPECT_EQ(midi.track_count, 3);
  ASSERT_EQ(midi.notes.size(), p.notes.size());
  // Both lists are sorted by onset, then pitch.
  int earlier = 0;
  for (size_t i = 0; i < p.notes.size(); ++i) {
    const scores::Note& n = p.notes[i];
    const testing::MidiNote& m = midi.notes[i];
    SCOPED_TRACE(n.ToString());
    EXPECT_EQ(m.pitch, n.pitch);
    EXPECT_NEAR(m.onset_s, n.onset_s, 1e-3);
    EXPECT_EQ(m.velocity, n.velocity);
    EXPECT_EQ(m.track, n.hand == scores::Hand::kRight ? 1 : 2);
    // The motion lets a key struck again soon up early (solver::PlayedReleases), never late.
    EXPECT_LE(m.release_s, n.release_s + 1e-3);
    EXPECT_GT(m.release_s, m.onset_s);
    earlier += m.release_s < n.release_s - 1e-3;
  }
  std::printf("%d of %zu notes released early for a repeated key\n", earlier, p.notes.size());
  fs::remove(out);
}

TEST(MidiCommand, MissingScoreAndUnwritableOutputFailWithoutAFile) {
  const fs::path out = fs::path(::testing::TempDir()) / "midi_command_missing.mid";
  fs::remove(out);
  EXPECT_NE(RunProgram("midi no/such/score.musicxml -o " + out.string()), 0);
  EXPECT_FALSE(fs::exists(out));
  const fs::path score = testing::SourceDir() / "scores/library/c_major_scale.musicxml";
  EXPECT_NE(RunProgram("midi " + score.string() + " -o /nonexistent-folder/x.mid"), 0);
  EXPECT_NE(RunProgram("midi " + score.string() + " --hands sideways -o " + out.string()), 0);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace ph
