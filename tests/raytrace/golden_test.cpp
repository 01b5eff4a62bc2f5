// Golden images: small scenes at low spp and a fixed seed, compared with the references in
// tests/raytrace/golden/ with a tolerance and an allowed fraction of outliers. The references
// change only through scripts/update_golden.sh (which sets PH_UPDATE_GOLDEN=1).
#include <gtest/gtest.h>

#include <functional>

#include "raytrace/render.h"
#include "tests/golden_image.h"
#include "tests/raytrace/test_scenes.h"
#include "tests/test_util.h"

namespace ph::raytrace {
namespace {

struct GoldenCase {
  const char* name;
  std::function<void(Scene*)> build;
  CameraParams camera;
  int width, height, spp;
};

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
  ph::testing::ExpectMatchesGolden(
      ph::testing::SourceDir() / "tests/raytrace/golden" / (std::string(g.name) + ".exr"),
      film.width, film.height, film.beauty);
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
