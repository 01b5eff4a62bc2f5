// The order in which a performer plays the written measures: repeats, endings, D.C., D.S.,
// Fine and Coda unfolded.
#pragma once

#include <vector>

#include "scores/written_score.h"

namespace ph::scores {

// Indices into `flow` (the first part's measures), in performance order. The rules:
// - a backward repeat (:|) goes back to the latest forward repeat (|:) before it (even one an
//   earlier :| already went back to), else to the measure after the last of the previous group
//   of endings, else to the start of the piece (as MuseScore 3 plays it), until it has been played
//   `times` times (default 2; with endings and no `times`, the largest ending number of its group
//   of endings, or 2 for a lone first ending); a forward repeat met again while repeating
//   does not restart the count; a :| that has had its passes is not taken again when a later
//   one goes back over it; a |: inside an ending starts a nested repeat;
// - a measure inside an ending (<ending type="start" number="1, 2"> up to the stop or
//   discontinue) is played only on the passes its numbers list;
// - D.C. (dacapo) and D.S. (dalsegno, to the measure with the same segno) jump at the end of
//   their measure, each at most once; after such a jump repeats are not taken again, only
//   the last ending of each group is played, Fine ends the piece at the end of its measure
//   and To Coda (tocoda) jumps to the measure with the same coda at the end of its measure;
// - jumps to a missing segno or coda are ignored with a warning.
// Throws ph::Error when more than kMaxUnfoldFactor × flow.size() measures would be played.
std::vector<int> UnfoldMeasures(const std::vector<MeasureFlow>& flow,
                                std::vector<Warning>* warnings);

// The order as written: 0, 1, …, n-1.
std::vector<int> MeasuresAsWritten(int count);

inline constexpr int kMaxUnfoldFactor = 100;

}  // namespace ph::scores
