// The performance as the motion plays it, shared by `pianohands midi` and `pianohands render`.
#pragma once

#include "scores/performance.h"
#include "solver/key_frames.h"

namespace ph::apps {

// `performance` with each note's release where the motion lets its key up (a key struck again
// soon after its release is let go earlier: solver::PlayedReleases); onsets, velocities and
// hands unchanged.
scores::Performance PlayedPerformance(scores::Performance performance,
                                      const solver::KeyFrameOptions& options);

}  // namespace ph::apps
