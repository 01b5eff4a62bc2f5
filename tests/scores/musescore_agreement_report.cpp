// Prints a Markdown table of our reader's agreement with MuseScore 3, one row per score.
//   musescore_agreement_report [--base DIR] [--verbose] SCORE... [--if-piano SCORE...]
// --base: names are printed relative to DIR; --verbose: the first mismatches of each score;
// --if-piano: the scores after it are kept only when they look like piano music (a part on two
// staves, or "piano" somewhere in the document, e.g. a part or instrument name).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/scores/agreement.h"

namespace {

namespace fs = std::filesystem;
using ph::testing::Agreement;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '|') c = ' ';
  }
  return s.size() > 110 ? s.substr(0, 107) + "..." : s;
}

bool LooksLikePiano(const fs::path& score) {
  std::string doc = ph::testing::RootDocument(Slurp(score), score.string());
  for (char& c : doc)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return doc.find("<staves>2</staves>") != std::string::npos ||
         doc.find("piano") != std::string::npos;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path base;
  bool verbose = false;
  bool if_piano = false;
  std::vector<fs::path> scores;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--base" && i + 1 < argc) {
      base = argv[++i];
    } else if (arg == "--verbose") {
      verbose = true;
    } else if (arg == "--if-piano") {
      if_piano = true;
    } else {
      try {
        if (!if_piano || LooksLikePiano(arg)) scores.emplace_back(arg);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "skipping %s: %s\n", arg.c_str(), e.what());
      }
    }
  }
  if (scores.empty()) {
    std::fprintf(stderr, "usage: musescore_agreement_report [--base DIR] [--verbose] SCORE...\n");
    return 2;
  }
  if (!ph::testing::HaveMuseScore()) {
    std::fprintf(stderr, "musescore_agreement_report: mscore3 is not on PATH\n");
    return 2;
  }

  std::printf(
      "| score | notes | excluded grace (of them at MuseScore's onset) / ornament / same key "
      "| onset+pitch within 2 ms | releases within 5%% | MuseScore notes (unmatched) | note "
      "|\n|---|---|---|---|---|---|---|\n");
  int total_compared = 0, total_matched = 0, total_rel = 0, total_rel_ok = 0;
  std::string details;
  for (const fs::path& score : scores) {
    const std::string name = base.empty() ? score.string() : fs::relative(score, base).string();
    try {
      const std::string bytes = Slurp(score);
      const ph::scores::Performance ours = ph::scores::ReadPerformance(score);
      const ph::testing::MidiFile theirs =
          ph::testing::ReadMidiFile(ph::testing::MuseScoreMidi(score, PH_MIDI_CACHE_DIR));
      const ph::testing::ScoreMarks marks = ph::testing::ReadScoreMarks(
          ph::testing::RootDocument(bytes, score.string()), score.string());
      const Agreement a = ph::testing::Compare(ours, theirs, marks);
      total_compared += a.compared;
      total_matched += a.onset_matched;
      total_rel += a.release_compared;
      total_rel_ok += a.release_matched;
      std::string note;
      if (std::abs(a.offset_s) > 0.002) note = "offset " + std::to_string(1e3 * a.offset_s) + " ms";
      if (!a.mismatches.empty()) {
        note += (note.empty() ? "" : "; ") + OneLine(a.mismatches.front());
      }
      std::printf(
          "| %s | %d | %d (%d) / %d / %d | %d/%d (%.1f%%) | %d/%d (%.1f%%) | %d (%d) | %s |\n",
          name.c_str(), a.ours, a.excluded_grace, a.grace_matched, a.excluded_ornament,
          a.excluded_same_key, a.onset_matched, a.compared, 100 * a.OnsetFraction(),
          a.release_matched, a.release_compared, 100 * a.ReleaseFraction(), a.theirs,
          a.theirs_unmatched, note.c_str());
      if (verbose && !a.mismatches.empty()) {
        details += "\n" + name + ": " + a.ToString() + "\n";
        for (const std::string& m : a.mismatches)
          details += "  " + m + "\n";
      }
    } catch (const std::exception& e) {
      std::printf("| %s | - | - | - | - | - | error: %s |\n", name.c_str(),
                  OneLine(e.what()).c_str());
    }
    std::fflush(stdout);
  }
  std::printf("| **all** | | | %d/%d (%.2f%%) | %d/%d (%.2f%%) | | |\n", total_matched,
              total_compared, total_compared ? 100.0 * total_matched / total_compared : 100.0,
              total_rel_ok, total_rel, total_rel ? 100.0 * total_rel_ok / total_rel : 100.0);
  if (verbose) std::printf("%s", details.c_str());
  return 0;
}
