// `pianohands info SCORE`: what the reader made of a score, as text, CSV or JSON.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/score_flags.h"

namespace ph::apps {
namespace {

struct InfoFlags {
  ScoreFlags score;
  bool notes = false;
  bool json = false;
};

nlohmann::json NoteJson(const scores::Note& n) {
  nlohmann::json j = {{"onset_s", n.onset_s},
                      {"release_s", n.release_s},
                      {"pitch", n.pitch},
                      {"hand", scores::ToString(n.hand)},
                      {"finger", nullptr},
                      {"velocity", n.velocity},
                      {"measure", n.measure_number},
                      {"voice", n.voice},
                      {"staff", n.staff},
                      {"grace", n.grace}};
  if (n.finger) j["finger"] = *n.finger;
  return j;
}

nlohmann::json PerformanceJson(const scores::Performance& p) {
  nlohmann::json j;
  j["title"] = p.title;
  j["source"] = p.source;
  j["duration_s"] = p.duration_s;
  j["parts"] = nlohmann::json::array();
  for (const auto& part : p.parts)
    j["parts"].push_back({{"id", part.id}, {"name", part.name}, {"staves", part.staves}});
  j["tempo_map"] = nlohmann::json::array();
  for (const auto& t : p.tempo_map)
    j["tempo_map"].push_back(
        {{"onset_s", t.onset_s}, {"onset_quarters", t.onset_quarters}, {"bpm", t.bpm}});
  j["notes_right"] = p.CountNotes(scores::Hand::kRight);
  j["notes_left"] = p.CountNotes(scores::Hand::kLeft);
  j["notes_fingered"] = p.CountFingered();
  j["notes"] = nlohmann::json::array();
  for (const auto& n : p.notes)
    j["notes"].push_back(NoteJson(n));
  j["warnings"] = nlohmann::json::array();
  for (const auto& w : p.warnings)
    j["warnings"].push_back(w.ToString());
  return j;
}

void PrintCsv(const scores::Performance& p) {
  std::printf("onset_s,release_s,pitch,hand,finger,velocity,measure,voice,staff\n");
  for (const auto& n : p.notes) {
    std::printf("%.6f,%.6f,%d,%s,%s,%d,%s,%d,%d\n", n.onset_s, n.release_s, n.pitch,
                scores::ToString(n.hand), n.finger ? std::to_string(*n.finger).c_str() : "",
                n.velocity, n.measure_number.c_str(), n.voice, n.staff);
  }
}

void PrintSummary(const scores::Performance& p) {
  std::printf("title:     %s\n", p.title.empty() ? "(none)" : p.title.c_str());
  std::printf("source:    %s\n", p.source.c_str());
  for (const auto& part : p.parts) {
    std::printf("part:      %s \"%s\" (%d %s)\n", part.id.c_str(), part.name.c_str(), part.staves,
                part.staves == 1 ? "staff" : "staves");
  }
  std::printf("tempo:    ");
  for (const auto& t : p.tempo_map)
    std::printf(" %.1f bpm at %.2f s;", t.bpm, t.onset_s);
  std::printf("\n");
  std::printf("duration:  %.2f s\n", p.duration_s);
  std::printf("notes:     %zu (right hand %d, left hand %d)\n", p.notes.size(),
              p.CountNotes(scores::Hand::kRight), p.CountNotes(scores::Hand::kLeft));
  std::printf("fingered:  %d of %zu\n", p.CountFingered(), p.notes.size());
  std::printf("warnings:  %zu\n", p.warnings.size());
  for (const auto& w : p.warnings)
    std::fprintf(stderr, "%s\n", w.ToString().c_str());
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto flags = std::make_shared<InfoFlags>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Read a score and print its title, parts, tempo map, duration and notes");
  AddScoreFlags(cmd, &flags->score);
  cmd->add_flag("--notes", flags->notes,
                "Print one CSV row per note: onset_s, release_s, pitch, hand, finger, velocity, "
                "measure, voice, staff");
  cmd->add_flag("--json", flags->json, "Print everything as one JSON document");
  cmd->callback([flags] {
    const scores::Performance p = flags->score.Read();
    if (flags->json) {
      std::cout << PerformanceJson(p).dump(2) << "\n";
    } else if (flags->notes) {
      PrintCsv(p);
    } else {
      PrintSummary(p);
    }
  });
}

}  // namespace ph::apps
