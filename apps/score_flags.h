// The flags every score-reading subcommand shares: the score, repeats, hands.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "scores/reader.h"

namespace ph::apps {

struct ScoreFlags {
  std::string score;
  bool as_written = false;
  std::string hands = "auto";

  scores::ReadOptions ToReadOptions() const;
  scores::Performance Read() const { return scores::ReadPerformance(score, ToReadOptions()); }
};

// Adds the positional SCORE and --as-written, --hands to `cmd`, stored in `flags`.
void AddScoreFlags(CLI::App* cmd, ScoreFlags* flags);

}  // namespace ph::apps
