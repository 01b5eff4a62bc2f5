// The shared score-reading flags.
#include "apps/score_flags.h"

namespace ph::apps {

scores::ReadOptions ScoreFlags::ToReadOptions() const {
  scores::ReadOptions o;
  o.unfold_repeats = !as_written;
  using Hands = scores::ReadOptions::HandAssignment;
  if (hands == "right") o.hands = Hands::kAllRight;
  if (hands == "left") o.hands = Hands::kAllLeft;
  if (hands == "swapped") o.hands = Hands::kSwapped;
  return o;
}

void AddScoreFlags(CLI::App* cmd, ScoreFlags* flags) {
  cmd->add_option("score", flags->score, "MusicXML (.musicxml, .xml) or compressed .mxl file")
      ->required();
  cmd->add_flag("--as-written", flags->as_written, "Do not unfold repeats, endings and jumps");
  cmd->add_option("--hands", flags->hands,
                  "Hand assignment: auto (staff 1 / first part right), right, left, swapped")
      ->check(CLI::IsMember({"auto", "right", "left", "swapped"}));
}

}  // namespace ph::apps
