// `pianohands compare`, rendering: eight tiny renders with one timing and the clips of
// scripts/compare_clips.sh (movies, grid, contact sheet, pairs) with their sizes.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/apps/run_program.h"
#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

const char* const kPatterns[] = {"Aa", "Ab", "Ba", "Bb", "Ca", "Cb", "Da", "Db"};

using testing::RunProgram;
using testing::RunShell;

fs::path Score() {
  return testing::SourceDir() / "scores/library/c_major_scale.musicxml";
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CompareRender, EightTinyRendersWithOneTimingAndTheirClips) {
  const fs::path dir = FreshDir("compare_render");
  const fs::path log = dir / "log";
  const fs::path out = dir / "cmp";
  ASSERT_EQ(RunProgram("compare " + Score().string() +
                           " --preset test --resolution 32x18 --spp 1 --frames 11-12"
                           " --progress quiet --threads 2 -o " +
                           out.string(),
                       log),
            0)
      << testing::ReadFile(log);
  const nlohmann::json record = nlohmann::json::parse(testing::ReadFile(out / "compare.json"));
  EXPECT_EQ(record.at("patterns").size(), 8u);
  for (const char* p : kPatterns) {
    for (const char* f : {"beauty.0011.exr", "beauty.0011.png", "beauty.0012.exr",
                          "beauty.0012.png", "render.json", "performance.mid", "motion.json"})
      EXPECT_TRUE(fs::exists(out / p / f)) << p << "/" << f;
    EXPECT_FALSE(fs::exists(out / p / "beauty.0010.exr")) << p;
    // The same frames at the same times for every pattern.
    const nlohmann::json r = nlohmann::json::parse(testing::ReadFile(out / p / "render.json"));
    EXPECT_EQ(r.at("pattern"), p);
    EXPECT_EQ(r.at("frame_count"), record.at("frame_count")) << p;
    EXPECT_EQ(r.at("first_frame_time_s"), record.at("first_frame_time_s")) << p;
    EXPECT_EQ(r.at("motion").at("method"), std::string(1, p[0]));
    // Frame 12 shows t = first + 11 / fps in every pattern, and says so in its EXR.
    auto in = OIIO::ImageInput::open((out / p / "beauty.0012.exr").string());
    ASSERT_TRUE(in) << p;
    EXPECT_EQ(in->spec().width, 32);
    EXPECT_EQ(in->spec().get_int_attribute("pianohands:frame"), 12);
    EXPECT_EQ(in->spec().get_string_attribute("pianohands:pattern"), p);
    const OIIO::ParamValue* t = in->spec().find_attribute("pianohands:timeSeconds");
    ASSERT_NE(t, nullptr) << p;
    EXPECT_NEAR(t->get<double>(), record.at("first_frame_time_s").get<double>() + 11 / 10.0, 1e-9)
        << p;
    in->close();
  }
  // Cb's pre-keying starts the timing before any group-a motion.
  const auto start = [&](const char* p) {
    return nlohmann::json::parse(testing::ReadFile(out / p / "motion.json"))
        .at("key_poses")
        .at("right")
        .at(0)
        .at("time_s")
        .get<double>();
  };
  EXPECT_LE(record.at("motion_start_s").get<double>(), std::min(start("Aa"), start("Cb")));

  // The clips: eight movies, the 4 x 2 grid, the contact sheet, the 28 pairs.
  const std::string script = (testing::SourceDir() / "scripts/compare_clips.sh").string();
  ASSERT_EQ(RunShell("bash " + script + " " + out.string() + " --no-audio --moments 0,100", log), 0)
      << testing::ReadFile(log);
  const auto size = [&](const fs::path& file) {
    RunShell("ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=p=0 " +
                 file.string(),
             dir / "size");
    std::string s = testing::ReadFile(dir / "size");
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r'))
      s.pop_back();
    return s;
  };
  EXPECT_EQ(size(out / "Aa.mp4"), "32,18");
  EXPECT_EQ(size(out / "grid.mp4"), "128,36");
  EXPECT_EQ(size(out / "contact_sheet.png"), "64,144");  // 2 moments × 8 patterns
  int pair_movies = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out / "pairs"))
    pair_movies += e.path().extension() == ".mp4";
  EXPECT_EQ(pair_movies, 28);
  EXPECT_EQ(size(out / "pairs/pair_01.mp4"), "64,18");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ph
