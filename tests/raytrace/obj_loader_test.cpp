// The OBJ/MTL reader: the test scene, material mapping, and errors with file:line:col.
#include "raytrace/obj_loader.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/test_util.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

TEST(ObjLoader, ReadsTheCornellBox) {
  const auto obj =
      LoadObj((ph::testing::SourceDir() / "tests/raytrace/data/cornell_box.obj").string());
  ASSERT_EQ(obj.materials.size(), 5u);
  EXPECT_EQ(obj.meshes.size(), 5u);
  EXPECT_TRUE(obj.warnings.empty());
  const auto& light = obj.materials[4];
  EXPECT_EQ(light.name, "light");
  EXPECT_FLOAT_EQ(light.emission.x, 17);
  EXPECT_EQ(obj.materials[3].kind, MaterialKind::kCoated);
  EXPECT_EQ(obj.materials[0].kind, MaterialKind::kDiffuse);
  // The sphere keeps its vertex normals; the walls have none.
  int with_normals = 0;
  for (const auto& m : obj.meshes)
    with_normals += !m.normals.empty();
  EXPECT_EQ(with_normals, 1);
}

TEST(ObjLoader, MtlMapping) {
  MtlValues m;
  m.name = "metal";
  m.kd = Color(0);
  m.ks = Color(0.9f);
  m.ns = 1000;
  const MaterialParams metal = ToMaterialParams(m);
  EXPECT_EQ(metal.kind, MaterialKind::kConductor);
  EXPECT_LT(metal.roughness, 0.25f);
  m.illum = 7;
  m.ni = 1.33f;
  EXPECT_EQ(ToMaterialParams(m).kind, MaterialKind::kDielectric);
  EXPECT_FLOAT_EQ(ToMaterialParams(m).ior, 1.33f);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  // The process id keeps parallel runs of the suite apart.
  const fs::path p = fs::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

void ExpectErrorAt(const std::string& text, int line, int column, const std::string& what) {
  const std::string path = WriteTemp("ph_bad.obj", text);
  try {
    LoadObj(path);
    FAIL() << "no error for " << text;
  } catch (const Error& e) {
    ASSERT_TRUE(e.where());
    EXPECT_EQ(e.where()->line, line) << e.what();
    EXPECT_EQ(e.where()->column, column) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(ObjLoader, BadInputNamesFileLineAndColumn) {
  ExpectErrorAt("v 0 0 0\nv 1 0 zero\n", 2, 7, "not a finite number");
  ExpectErrorAt("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, 7, "out of range");
  ExpectErrorAt("v 0 0 0\nv 1 0 0\nf 1 2\n", 3, 1, "at least three");
  ExpectErrorAt("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n", 4, 3, "texture index");
  ExpectErrorAt("mtllib none.mtl\n", 0, 0, "cannot open");
  EXPECT_THROW(LoadObj(WriteTemp("ph_empty.obj", "# nothing\n")), Error);
}

TEST(ObjLoader, NegativeIndicesAndPolygons) {
  const std::string path =
      WriteTemp("ph_quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\nfoo bar\n");
  const auto obj = LoadObj(path);
  ASSERT_EQ(obj.meshes.size(), 1u);
  EXPECT_EQ(obj.meshes[0].indices.size(), 6u);
  ASSERT_EQ(obj.warnings.size(), 1u);
  EXPECT_NE(obj.warnings[0].find(":6:1: ignored 'foo'"), std::string::npos);
  fs::remove(path);
}

}  // namespace
}  // namespace ph::raytrace
