// Golden-image comparison shared by the raytrace and scene suites: a film against its reference
// EXR in the source tree, with a tolerance and an allowed outlier fraction. References change
// only through scripts/update_golden.sh, which sets PH_UPDATE_GOLDEN=1.
#pragma once

#include <filesystem>
#include <vector>

#include "raytrace/vec.h"

namespace ph::testing {

// Compares `beauty` (width × height linear RGB, rows from the top) with `golden`, adding
// GoogleTest failures. A pixel is an outlier when a channel differs by more than 0.02 + 5% of
// the reference; at most 1% of pixels may be outliers and the mean difference stays below 0.005.
// Under PH_UPDATE_GOLDEN it writes the reference instead and skips the test.
void ExpectMatchesGolden(const std::filesystem::path& golden, int width, int height,
                         const std::vector<raytrace::Color>& beauty);

}  // namespace ph::testing
