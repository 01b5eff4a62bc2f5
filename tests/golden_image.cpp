// Golden-image comparison with tolerances, and its refresh under PH_UPDATE_GOLDEN.
#include "tests/golden_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "raytrace/image_io.h"

namespace ph::testing {

namespace fs = std::filesystem;

constexpr float kAbsTolerance = 0.02f, kRelTolerance = 0.05f, kOutlierFraction = 0.01f;

void ExpectMatchesGolden(const fs::path& golden, int width, int height,
                         const std::vector<raytrace::Color>& beauty) {
  if (std::getenv("PH_UPDATE_GOLDEN")) {
    fs::create_directories(golden.parent_path());
    raytrace::WriteRgbExr(golden.string(), width, height, beauty);
    GTEST_SKIP() << "updated " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update_golden.sh";
  int w, h;
  const auto ref = raytrace::ReadRgb(golden.string(), &w, &h);
  ASSERT_EQ(w, width);
  ASSERT_EQ(h, height);
  ASSERT_EQ(ref.size(), beauty.size());
  size_t outliers = 0;
  double diff = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    bool outlier = false;
    for (int c = 0; c < 3; ++c) {
      const float d = std::abs(beauty[i][c] - ref[i][c]);
      diff += d;
      outlier |= d > kAbsTolerance + kRelTolerance * std::abs(ref[i][c]);
    }
    outliers += outlier;
  }
  EXPECT_LE(outliers, kOutlierFraction * ref.size()) << golden;
  EXPECT_LT(diff / (3 * ref.size()), 0.005) << golden;
}

}  // namespace ph::testing
