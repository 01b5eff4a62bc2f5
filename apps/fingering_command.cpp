// `pianohands fingering SCORE`: the score's notes with the fingers played, given or chosen.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/score_flags.h"
#include "solver/fingering.h"

namespace ph::apps {
namespace {

struct FingeringFlags {
  ScoreFlags score;
  bool csv = false;
  bool ignore_given = false;
  double hand_length_mm = solver::FingeringOptions{}.hand_length_mm;
};

const char* SourceName(solver::FingerSource source) {
  return source == solver::FingerSource::kGiven ? "given" : "chosen";
}

void PrintCsv(const scores::Performance& p, const std::vector<solver::FingerSource>& sources) {
  std::printf("onset_s,pitch,hand,finger,source\n");
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    const scores::Note& n = p.notes[i];
    std::printf("%.6f,%d,%s,%d,%s\n", n.onset_s, n.pitch, scores::ToString(n.hand),
                n.finger.value_or(0), SourceName(sources[i]));
  }
}

void PrintText(const scores::Performance& p, const std::vector<solver::FingerSource>& sources) {
  int given = 0;
  for (solver::FingerSource s : sources)
    given += s == solver::FingerSource::kGiven;
  std::printf("%s: %zu notes, %d fingers given, %zu chosen\n", p.source.c_str(), p.notes.size(),
              given, p.notes.size() - static_cast<std::size_t>(given));
  std::printf("%10s  %-7s %5s  %-5s %6s  %s\n", "onset_s", "measure", "pitch", "hand", "finger",
              "source");
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    const scores::Note& n = p.notes[i];
    std::printf("%10.3f  %-7s %5d  %-5s %6d  %s\n", n.onset_s, n.measure_number.c_str(), n.pitch,
                scores::ToString(n.hand), n.finger.value_or(0), SourceName(sources[i]));
  }
}

}  // namespace

void AddFingeringCommand(CLI::App& app) {
  auto flags = std::make_shared<FingeringFlags>();
  CLI::App* cmd = app.add_subcommand(
      "fingering", "Print every note of a score with its finger: given by the score or chosen");
  AddScoreFlags(cmd, &flags->score);
  cmd->add_flag("--csv", flags->csv, "Print CSV: onset_s,pitch,hand,finger,source(given|chosen)");
  cmd->add_flag("--ignore-given", flags->ignore_given,
                "Drop the score's fingers and choose every finger");
  cmd->add_option("--hand-length-mm", flags->hand_length_mm,
                  "Hand length, wrist crease to middle fingertip, mm")
      ->check(CLI::Range(100.0, 300.0));
  cmd->callback([flags] {
    scores::Performance p = flags->score.Read();
    if (flags->ignore_given)
      for (scores::Note& n : p.notes)
        n.finger.reset();
    solver::FingeringOptions options;
    options.hand_length_mm = flags->hand_length_mm;
    const std::vector<solver::FingerSource> sources = solver::AssignFingering(p, options);
    if (flags->csv) {
      PrintCsv(p, sources);
    } else {
      PrintText(p, sources);
    }
  });
}

}  // namespace ph::apps
