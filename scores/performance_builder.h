// Laying the written measures of all parts in time: unfolded measure order, tempo map,
// seconds, merged ties, grace-note timing, velocities and hands.
#pragma once

#include <vector>

#include "scores/reader.h"
#include "scores/written_score.h"

namespace ph::scores {

// Fills notes, tempo_map, duration_s and parts of `out` (title, source and the warnings found
// so far are left as they are; new warnings are appended). `parts` must not be empty.
void BuildPerformance(const std::vector<WrittenPart>& parts, const ReadOptions& options,
                      Performance* out);

}  // namespace ph::scores
