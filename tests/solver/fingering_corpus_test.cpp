// The fingering fallback against human fingerings (corpus and bundled scores): general match rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scores/reader.h"
#include "solver/fingering.h"
#include "tests/test_util.h"

namespace ph::solver {
namespace {

struct MatchCount {
  int fingered = 0;  // notes with a human finger
  int matches = 0;   // of those, where AssignFingering chose the same one
  double Rate() const { return fingered ? static_cast<double>(matches) / fingered : 0.0; }
};

// The standard protocol (Nakamura et al. 2020): strip every given finger, choose all of them
// with no anchors, and compare with the human ones on the notes that had one. The score is read
// as written, so that a repeated passage counts once.
MatchCount Match(const std::filesystem::path& path) {
  scores::ReadOptions read;
  read.unfold_repeats = false;
  scores::Performance performance = scores::ReadPerformance(path, read);
  std::vector<std::optional<int>> human;
  for (auto& note : performance.notes) {
    human.push_back(note.finger);
    note.finger.reset();
  }
  AssignFingering(performance);
  MatchCount count;
  for (std::size_t i = 0; i < human.size(); ++i) {
    if (!human[i]) continue;
    ++count.fingered;
    if (performance.notes[i].finger == human[i]) ++count.matches;
  }
  return count;
}

// The corpus files that carry human fingerings, relative to the corpus root.
std::vector<std::string> FingeredFiles() {
  std::vector<std::string> files = {"pianoplayer/scores/mozart_fantasy.xml"};
  for (int n = 1; n <= 4; ++n)
    files.push_back("music21/corpus/schumann_clara/polonaise_op1n" + std::to_string(n) + ".mxl");
  std::vector<std::string> osmd;
  for (const auto& entry :
       std::filesystem::directory_iterator(::ph::testing::CorpusDir() / "osmd-test-data")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("test_fingering_", 0) == 0) osmd.push_back("osmd-test-data/" + name);
  }
  std::sort(osmd.begin(), osmd.end());
  files.insert(files.end(), osmd.begin(), osmd.end());
  return files;
}

TEST(FingeringCorpusTest, GeneralMatchRateAgainstHumanFingerings) {
  PH_REQUIRE_CORPUS();
  MatchCount total;
  for (const std::string& file : FingeredFiles()) {
    const MatchCount c = Match(::ph::testing::CorpusDir() / file);
    std::printf("%-80s %5d fingered  %5.1f %% match\n", file.c_str(), c.fingered, 100 * c.Rate());
    total.fingered += c.fingered;
    total.matches += c.matches;
  }
  std::printf("%-80s %5d fingered  %5.1f %% match\n", "all", total.fingered, 100 * total.Rate());
  // 172 fingered notes (mozart_fantasy 69, the polonaises 57, OSMD 46) of which 116 (67.4 %)
  // matched when this was written. Published statistical models reach 61–65 % on fully
  // fingered pieces and two pianists agree on about 71 %; the floor leaves a few notes of slack
  // for changes (in the reader too) that are neutral on average.
  EXPECT_GE(total.fingered, 160);
  EXPECT_GE(total.Rate(), 0.64);
  // Mozart's fantasy alone, the largest file (49 of 69 matched).
  EXPECT_GE(Match(::ph::testing::CorpusDir() / "pianoplayer/scores/mozart_fantasy.xml").Rate(),
            0.65);
}

// The bundled example scores carry a finger on every note (standard textbook fingerings): the
// same protocol, without the corpus. 331 of 472 (70.1 %) matched when the defaults were tuned.
TEST(FingeringCorpusTest, GeneralMatchRateOnTheBundledScores) {
  MatchCount total;
  for (const char* name :
       {"c_major_scale", "chord_progression", "fur_elise", "k545_opening", "thumb_under"}) {
    const std::string file = std::string("scores/library/") + name + ".musicxml";
    const MatchCount c = Match(::ph::testing::SourceDir() / file);
    std::printf("%-40s %5d fingered  %5.1f %% match\n", file.c_str(), c.fingered, 100 * c.Rate());
    total.fingered += c.fingered;
    total.matches += c.matches;
  }
  std::printf("%-40s %5d fingered  %5.1f %% match\n", "all", total.fingered, 100 * total.Rate());
  EXPECT_GE(total.fingered, 450);
  EXPECT_GE(total.Rate(), 0.67);
}

}  // namespace
}  // namespace ph::solver
