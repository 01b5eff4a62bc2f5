// Reading MusicXML (.musicxml, .xml, .mxl) into a Performance.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "scores/performance.h"

namespace ph::scores {

struct ReadOptions {
  // Play repeats, endings, D.C./D.S./Fine/Coda as a performer would; false reads the score as
  // written, once from start to end.
  bool unfold_repeats = true;
  // Tempo in quarter notes per minute when the score gives none before its first note.
  double default_tempo_bpm = 120;
  // Length of a grace note (it steals this much from the note that follows, or from the one
  // before for an after-grace), and its cap as a fraction of the neighbour it steals from.
  double grace_duration_s = 0.06;
  double grace_max_fraction = 0.5;
  // Velocity when no dynamics are given (mf).
  int default_velocity = 80;

  // Which hand plays what. kAuto: a two-staff part gives staff 1 to the right hand and staff 2
  // to the left; with two single-staff parts the first is the right hand; a single one-staff
  // part is the right hand unless its clef says bass.
  enum class HandAssignment { kAuto, kAllRight, kAllLeft, kSwapped };
  HandAssignment hands = HandAssignment::kAuto;

  // Refuse .mxl archives whose root file inflates past this size.
  std::size_t max_inflated_bytes = 64u << 20;
};

// Reads the score at `path`. Throws ph::Error ("file:line:col: what is wrong") on bad input.
Performance ReadPerformance(const std::filesystem::path& path, const ReadOptions& options = {});

// Reads a score already in memory: the bytes of a MusicXML document (UTF-8 or UTF-16 with BOM)
// or of an .mxl archive (detected by its zip signature). `name` is used in error messages.
Performance ReadPerformanceFromBytes(std::string_view bytes, const std::string& name,
                                     const ReadOptions& options = {});

}  // namespace ph::scores
