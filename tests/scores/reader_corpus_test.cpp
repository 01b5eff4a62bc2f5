// Every MusicXML file of the shared corpus is either read or refused with a ph::Error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/test_util.h"

namespace ph::scores {
namespace {

bool IsScoreFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".xml" || ext == ".musicxml" || ext == ".mxl";
}

void ExpectSane(const Performance& p, const std::string& file) {
  ASSERT_FALSE(p.tempo_map.empty()) << file;
  EXPECT_EQ(p.tempo_map[0].onset_s, 0) << file;
  EXPECT_TRUE(std::isfinite(p.duration_s)) << file;
  std::map<int, double> last_release;
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    const Note& n = p.notes[i];
    ASSERT_TRUE(std::isfinite(n.onset_s) && std::isfinite(n.release_s))
        << file << " " << n.ToString();
    ASSERT_GT(n.release_s, n.onset_s) << file << " " << n.ToString();
    ASSERT_GE(n.onset_s, 0) << file << " " << n.ToString();
    ASSERT_LE(n.release_s, p.duration_s + 1e-9) << file << " " << n.ToString();
    ASSERT_TRUE(n.velocity >= 1 && n.velocity <= 127) << file << " " << n.ToString();
    if (n.finger) {
      ASSERT_TRUE(*n.finger >= 1 && *n.finger <= 5) << file;
    }
    // One key, one press at a time.
    auto held = last_release.find(n.pitch);
    if (held != last_release.end()) {
      ASSERT_LE(held->second, n.onset_s + 1e-9) << file << " " << n.ToString();
    }
    last_release[n.pitch] = n.release_s;
    if (i > 0) {
      const Note& m = p.notes[i - 1];
      ASSERT_TRUE(m.onset_s < n.onset_s || (m.onset_s == n.onset_s && m.pitch <= n.pitch)) << file;
    }
  }
}

TEST(ReaderCorpus, EveryFileReadsOrIsRefusedWithAnError) {
  PH_REQUIRE_CORPUS();
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(::ph::testing::CorpusDir())) {
    if (e.is_regular_file() && IsScoreFile(e.path())) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  int read = 0, refused = 0, notes = 0;
  for (const auto& f : files) {
    const std::string name = std::filesystem::relative(f, ::ph::testing::CorpusDir()).string();
    for (bool unfold : {true, false}) {
      ReadOptions options;
      options.unfold_repeats = unfold;
      try {
        const Performance p = ReadPerformance(f, options);
        ExpectSane(p, name);
        if (unfold) {
          ++read;
          notes += static_cast<int>(p.notes.size());
        }
      } catch (const Error& e) {
        if (unfold) {
          ++refused;
          std::printf("refused: %s\n", e.what());
        }
      }
      // Any other exception escapes and fails the test.
    }
  }
  std::printf("corpus: %d files read (%d notes), %d refused, of %zu\n", read, notes, refused,
              files.size());
  EXPECT_GT(read, refused);
}

std::string MeasureOrder(const Performance& p) {
  std::string s;
  int last = -1;
  for (const Note& n : p.notes) {
    if (n.measure == last) continue;
    last = n.measure;
    s += (s.empty() ? "" : " ") + n.measure_number;
  }
  return s;
}

// Known answers on corpus files that exercise the hard cases (see the corpus' SOURCES.md).
TEST(ReaderCorpus, KnownAnswers) {
  PH_REQUIRE_CORPUS();
  const auto corpus = ::ph::testing::CorpusDir();
  const auto lily = corpus / "lilypond-musicxml-suite";
  // Repeats with two endings, and nested in endings.
  EXPECT_EQ(MeasureOrder(ReadPerformance(lily / "45b-RepeatWithAlternatives.xml")), "1 2 1 3 4");
  EXPECT_EQ(MeasureOrder(ReadPerformance(lily / "45i-Repeats-Nested.xml")), "1 2 3 3 4 1 5 5 6 7");
  // Metronome marks: dotted quarter = 100 is 150 quarters a minute.
  const Performance metronome = ReadPerformance(lily / "31c-MetronomeMarks.xml");
  ASSERT_GE(metronome.tempo_map.size(), 2u);
  EXPECT_DOUBLE_EQ(metronome.tempo_map[0].bpm, 150);
  EXPECT_DOUBLE_EQ(metronome.tempo_map[1].bpm, 115.5);
  // Divisions change mid-piece: quarters, then halves, at 120 bpm.
  const Performance divisions = ReadPerformance(lily / "03c-Rhythm-DivisionChange.xml");
  ASSERT_GE(divisions.notes.size(), 6u);
  EXPECT_DOUBLE_EQ(divisions.notes[4].onset_s, 2.0);
  EXPECT_DOUBLE_EQ(divisions.notes[5].onset_s, 3.0);
  // Guitar frame fingerings are not piano fingers.
  EXPECT_EQ(ReadPerformance(lily / "71c-ChordsFrets.xml").CountFingered(), 0);
  // UTF-16 with BOM, and a file that declares UTF-16 but is ASCII.
  const auto osmd = corpus / "osmd-test-data";
  EXPECT_EQ(ReadPerformance(osmd / "test_UTF16LEBOM_decoding_nested_tuplet.musicxml").notes.size(),
            5u);
  const Performance sibelius =
      ReadPerformance(osmd / "test_fingerings_multiple_per_note_sibelius.musicxml");
  ASSERT_EQ(sibelius.notes.size(), 5u);
  EXPECT_EQ(sibelius.CountFingered(), 5);
  // partitura's unfolding of voltas numbered "1, 4, 5" agrees with its expected result.
  const auto partitura = corpus / "partitura-tests";
  const Performance unfolded = ReadPerformance(partitura / "test_unfold_volta_numbers.xml");
  const Performance expected = ReadPerformance(partitura / "test_unfold_volta_numbers_result.xml");
  ASSERT_EQ(unfolded.notes.size(), expected.notes.size());
  for (std::size_t i = 0; i < unfolded.notes.size(); ++i) {
    EXPECT_EQ(unfolded.notes[i].pitch, expected.notes[i].pitch) << i;
    EXPECT_DOUBLE_EQ(unfolded.notes[i].onset_s, expected.notes[i].onset_s) << i;
  }
}

}  // namespace
}  // namespace ph::scores
