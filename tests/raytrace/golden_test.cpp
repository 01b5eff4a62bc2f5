// Golden images: small scenes at low spp and a fixed seed, compared with the references in
// tests/raytrace/golden/ with a tolerance and an allowed fraction of outliers. The references
// change only through scripts/update_golden.sh (which sets PH_UPDATE_GOLDEN=1).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>

#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "tests/raytrace/test_scenes.h"
#include "tests/test_util.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

struct GoldenCase {
  const char* name;
  std::function<void(Scene*)> build;
  CameraParams camera;
  int width, height, spp;
};

// A pixel is an outlier when a channel differs by more than 0.02 + 5% of the reference;
// at most 1% of pixels may be outliers, and the mean difference must stay below 0.005.
constexpr float kAbsTolerance = 0.02f, kRelTolerance = 0.05f, kOutlierFraction = 0.01f;

void CheckGolden(const GoldenCase& g) {
  Scene scene;
  g.build(&scene);
  scene.Commit();
  RenderOptions o;
  o.width = g.width;
  o.height = g.height;
  o.spp = g.spp;
  o.seed = 1234;
  RenderStats stats;
  const Film film = Render(scene, Camera(g.camera, g.width, g.height), o, &stats);
  EXPECT_EQ(stats.non_finite, 0u);
  const fs::path golden =
      ph::testing::SourceDir() / "tests/raytrace/golden" / (std::string(g.name) + ".exr");
  if (std::getenv("PH_UPDATE_GOLDEN")) {
    fs::create_directories(golden.parent_path());
    WriteRgbExr(golden.string(), film.width, film.height, film.beauty);
    GTEST_SKIP() << "updated " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update_golden.sh";
  int w, h;
  const auto ref = ReadRgb(golden.string(), &w, &h);
  ASSERT_EQ(w, film.width);
  ASSERT_EQ(h, film.height);
  int outliers = 0;
  double diff = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    bool outlier = false;
    for (int c = 0; c < 3; ++c) {
      const float d = std::abs(film.beauty[i][c] - ref[i][c]);
      diff += d;
      outlier |= d > kAbsTolerance + kRelTolerance * std::abs(ref[i][c]);
    }
    outliers += outlier;
  }
  EXPECT_LE(outliers, kOutlierFraction * ref.size()) << g.name;
  EXPECT_LT(diff / (3 * ref.size()), 0.005) << g.name;
}

TEST(Golden, CornellBox) {
  CheckGolden({"cornell_box", testing::LoadCornellBox, testing::CornellCamera(), 64, 64, 16});
}

TEST(Golden, MaterialSpheres) {
  CheckGolden({"material_spheres", testing::BuildMaterialSpheres, testing::MaterialSpheresCamera(),
               96, 64, 16});
}

}  // namespace
}  // namespace ph::raytrace
