// `pianohands midi SCORE -o out.mid`: the performance the motion plays, as a Standard MIDI File.
#include "apps/midi_command.h"

#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/motion_json.h"
#include "apps/score_flags.h"
#include "scores/midi_writer.h"
#include "solver/fingering.h"

namespace ph::apps {

scores::Performance PlayedPerformance(scores::Performance performance,
                                      const solver::KeyFrameOptions& options) {
  const std::vector<double> releases = solver::PlayedReleases(performance, options);
  for (size_t i = 0; i < performance.notes.size(); ++i)
    performance.notes[i].release_s = releases[i];
  return performance;
}

namespace {

struct MidiFlags {
  ScoreFlags score;
  std::string keyframes = "b";
  std::string output;
};

void Run(const MidiFlags& flags) {
  scores::Performance p = flags.score.Read();
  solver::AssignFingering(p);
  MotionConfig config;
  config.keyframes = flags.keyframes;
  const scores::Performance played = PlayedPerformance(p, ToMotionOptions(config).key_frames);
  scores::WriteMidiFile(flags.output, played);
  std::fprintf(stderr, "%s: %d right-hand + %d left-hand notes, %.3f s -> %s\n",
               flags.score.score.c_str(), played.CountNotes(scores::Hand::kRight),
               played.CountNotes(scores::Hand::kLeft), played.duration_s, flags.output.c_str());
}

}  // namespace

void AddMidiCommand(CLI::App& app) {
  auto flags = std::make_shared<MidiFlags>();
  CLI::App* cmd = app.add_subcommand(
      "midi", "Write the performance the motion plays as a Standard MIDI File (a track a hand)");
  AddScoreFlags(cmd, &flags->score);
  cmd->add_option("--keyframes", flags->keyframes, "Key-frame group of the motion: a or b")
      ->check(CLI::IsMember({"a", "b"}));
  cmd->add_option("-o,--output", flags->output, "Output .mid file")->required();
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace ph::apps
