// Reading one MusicXML part, measure by measure, into a WrittenPart (positions in quarters).
#pragma once

#include <pugixml.hpp>

#include <string>
#include <vector>

#include "scores/text_encoding.h"
#include "scores/written_score.h"

namespace ph::scores {

// Where the document came from, to turn nodes into file:line:col and collect warnings.
struct DocContext {
  std::string name;  // "score.musicxml" or "archive.mxl:root.xml"
  const LineIndex* lines = nullptr;
  std::vector<Warning>* warnings = nullptr;

  SourceLocation At(pugi::xml_node node) const;
  void Warn(pugi::xml_node node, const std::string& message) const;
};

// The ReadOptions that matter while reading a part (see scores/reader.h).
struct PartOptions {
  bool strict_divisions = false;
  bool spread_chord_fingerings = true;
};

// One measure of one part: `measure` carries the attributes (number, implicit), `content` the
// music data. They are the same node in score-partwise and differ in score-timewise.
struct MeasureNodes {
  pugi::xml_node measure;
  pugi::xml_node content;
};

// Reads the measures of one part. Throws ph::Error with the element's file:line:col for a
// duration before any <divisions> (unless it is a note whose <type> gives its length and
// `options.strict_divisions` is false: then a warning), negative or absurd durations (past
// kMaxMeasureQuarters), and unreadable pitches. `default_velocity` is not applied here:
// velocities are marks (WrittenMeasure::velocities) resolved later in performance order.
WrittenPart ReadPart(const Part& info, const std::vector<MeasureNodes>& measures,
                     const DocContext& ctx, const PartOptions& options);

// No note or measure may be longer than this many quarter notes (a sanity bound that keeps
// corrupt files from producing hour-long measures).
inline constexpr double kMaxMeasureQuarters = 4096;

}  // namespace ph::scores
