// `pianohands render`, run as a user runs it: a two-frame render of a bundled score, its
// record, a rerun that resumes, and bad input.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/run_program.h"
#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

using testing::RunProgram;

fs::path Score() {
  return testing::SourceDir() / "scores/library/c_major_scale.musicxml";
}

TEST(RenderCommand, TwoTinyFramesTheirRecordAndAResumedRerun) {
  const fs::path dir = fs::path(::testing::TempDir()) / "render_command_test";
  fs::remove_all(dir);
  const std::string args = "render " + Score().string() +
                           " --preset test --resolution 16x9 --spp 1 --frames 2-3 --fps 10"
                           " --progress json -o " +
                           (dir / "b.%04d.exr").string();
  const fs::path log = dir.string() + ".log";
  ASSERT_EQ(RunProgram(args, log), 0) << testing::ReadFile(log);
  for (const char* name : {"b.0002.exr", "b.0002.png", "b.0003.exr", "b.0003.png", "render.json",
                           "performance.mid", "scene.toml"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "b.0001.exr"));
  // One JSON progress line a frame.
  EXPECT_NE(testing::ReadFile(log).find("{\"frame\": 3, \"time\": "), std::string::npos);

  const nlohmann::json record = nlohmann::json::parse(testing::ReadFile(dir / "render.json"));
  EXPECT_EQ(record["frames_per_second"], 10.0);
  EXPECT_EQ(record["png_pattern"], "b.%04d.png");
  EXPECT_EQ(record["score_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(record["options"]["spp"], 1);
  const double start = record["motion_start_s"], end = record["motion_end_s"];
  EXPECT_DOUBLE_EQ(record["first_frame_time_s"].get<double>(), start - 0.5);
  EXPECT_DOUBLE_EQ(record["audio_offset_s"].get<double>(), 0.5 - start);
  EXPECT_GE(record["frame_count"].get<int>(), static_cast<int>((end - start + 1.5) * 10));

  // Frame 3 shows t = start − lead-in + 2 / fps and says so.
  auto in = OIIO::ImageInput::open((dir / "b.0003.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_int_attribute("pianohands:frame"), 3);
  const OIIO::ParamValue* t = in->spec().find_attribute("pianohands:timeSeconds");
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->get<double>(), start - 0.5 + 0.2, 1e-9);
  EXPECT_EQ(in->spec().get_string_attribute("pianohands:camera"), "overhead");
  in->close();

  // A rerun finds both frames complete and leaves their bytes alone.
  const std::string exr = testing::ReadFile(dir / "b.0002.exr");
  ASSERT_EQ(RunProgram(args, log), 0) << testing::ReadFile(log);
  EXPECT_EQ(testing::ReadFile(log).find("\"frame\""), std::string::npos);
  EXPECT_TRUE(testing::ReadFile(dir / "b.0002.exr") == exr);
  fs::remove_all(dir);
}

TEST(RenderCommand, BadInputFailsWithAMessageAndNoFrame) {
  const fs::path dir = fs::path(::testing::TempDir()) / "render_command_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log";
  const std::string out = " -o " + (dir / "b.%04d.exr").string();
  const std::string score = " " + Score().string() + " --preset test";
  const fs::path bad_presets = dir.string() + "_presets.toml";
  std::ofstream(bad_presets) << "[test]\nspp = 0\n";
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"render " + Score().string() + " --preset bogus" + out, "unknown preset 'bogus'"},
      {"render" + score + " --render-config " + bad_presets.string() + out,
       bad_presets.string() + ":2:7: test.spp must be"},
      {"render" + score + " --denoise --no-denoise" + out, "--no-denoise"},
      {"render" + score + " --skin waxy" + out, "--skin"},
      {"render no/such/score.musicxml" + out, "no/such/score.musicxml"},
      {"render" + score + " --frames 1-3,x" + out, "'x'"},
      {"render" + score + " --frames 1-100000" + out, "'1-100000'"},
      {"render" + score + " --resolution 0x9" + out, "--resolution"},
      {"render" + score + " --camera sideways" + out, "--camera"},
      {"render" + score + " -o " + (dir / "b.png").string(), ".exr"},
      {"render" + score + " --chunk 2" + out, "SLURM_ARRAY_TASK_ID"},
      {"render" + score + " -o " + (dir / "log/sub/b.%04d.exr").string(), "output folder"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    EXPECT_NE(RunProgram(c.args, log), 0);
    const std::string message = testing::ReadFile(log);
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "log") << "left behind: " << e.path();
}

// Adaptive sampling with a budget, driven by the denoiser's own error: the EXR holds each
// pixel's samples, which add up to the budget, and the record states the settings; without the
// denoiser the same preset is an error.
TEST(RenderCommand, AnAdaptiveBudgetByTheDenoisersError) {
  const fs::path dir = fs::path(::testing::TempDir()) / "render_command_adaptive";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path presets = dir / "presets.toml";
  std::ofstream(presets) << "[tiny]\nwidth = 16\nheight = 10\nspp = 32\nfps = 10\n"
                            "denoise = true\ndenoise_regression = true\nskin = \"surface\"\n"
                            "[tiny.adaptive]\nenabled = true\nmin_spp = 4\nmean_spp = 6.5\n"
                            "dark_floor = 0.1\nerror = \"denoised\"\n";
  const std::string base = "render " + Score().string() + " --render-config " + presets.string() +
                           " --preset tiny --frames 2 --progress quiet";
  const fs::path log = dir / "log";
  ASSERT_EQ(RunProgram(base + " -o " + (dir / "a/b.%04d.exr").string(), log), 0)
      << testing::ReadFile(log);
  const nlohmann::json a = nlohmann::json::parse(testing::ReadFile(dir / "a/render.json"));
  EXPECT_EQ(a["options"]["adaptive"]["error"], "denoised");
  EXPECT_EQ(a["options"]["adaptive"]["mean_spp"], 6.5);
  auto in = OIIO::ImageInput::open((dir / "a/b.0002.exr").string());
  ASSERT_TRUE(in);
  const int c = in->spec().channelindex("samples.Y");
  ASSERT_GE(c, 0);
  std::vector<float> n(16 * 10);
  ASSERT_TRUE(in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, n.data()));
  double total = 0;
  for (const float v : n) {
    EXPECT_GE(v, 4);
    EXPECT_LE(v, 32);
    total += v;
  }
  EXPECT_EQ(total, 6.5 * 16 * 10);
  EXPECT_FLOAT_EQ(in->spec().get_float_attribute("pianohands:meanSpp"), 6.5f);
  in->close();
  EXPECT_NE(RunProgram(base + " --no-denoise -o " + (dir / "b/b.%04d.exr").string(), log), 0);
  EXPECT_NE(testing::ReadFile(log).find("needs the denoiser"), std::string::npos)
      << testing::ReadFile(log);
  fs::remove_all(dir);
}

// A presets file of the user's: a new preset with its own size, denoising and skin, which the
// record and the EXR state; flags still override it.
TEST(RenderCommand, AUsersPresetsFileAndFlagsOverIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "render_command_presets";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path presets = dir / "presets.toml";
  std::ofstream(presets) << "[tiny]\nwidth = 16\nheight = 10\nspp = 1\nfps = 10\n"
                            "denoise = true\nskin = \"surface\"\n";
  const std::string base = "render " + Score().string() + " --render-config " + presets.string() +
                           " --preset tiny --frames 2 --progress quiet";
  const fs::path log = dir / "log";
  ASSERT_EQ(RunProgram(base + " -o " + (dir / "a/b.%04d.exr").string(), log), 0)
      << testing::ReadFile(log);
  const nlohmann::json a = nlohmann::json::parse(testing::ReadFile(dir / "a/render.json"));
  EXPECT_EQ(a["options"]["preset"], "tiny");
  EXPECT_EQ(a["options"]["width"], 16);
  EXPECT_EQ(a["options"]["height"], 10);
  EXPECT_EQ(a["options"]["denoise"], true);
  EXPECT_EQ(a["options"]["skin"], "surface");
  EXPECT_EQ(a["frames_per_second"], 10.0);
  auto in = OIIO::ImageInput::open((dir / "a/b.0002.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 16);
  EXPECT_EQ(in->spec().get_string_attribute("pianohands:denoise"), "on");
  EXPECT_EQ(in->spec().get_string_attribute("pianohands:skin"), "surface");
  EXPECT_NE(in->spec().channelindex("raw.R"), -1);  // the denoised frame keeps the raw beauty
  // The skin written beside the frames is the surface one the frames show.
  const std::string look = testing::ReadFile(dir / "a/scene.toml");
  const size_t skin = look.find("[player.skin]");
  ASSERT_NE(skin, std::string::npos);
  EXPECT_EQ(look.substr(look.find("kind = ", skin), 15), "kind = 'coated'");

  ASSERT_EQ(RunProgram(base + " --no-denoise --skin subsurface --spp 2 -o " +
                           (dir / "b/b.%04d.exr").string(),
                       log),
            0)
      << testing::ReadFile(log);
  const nlohmann::json b = nlohmann::json::parse(testing::ReadFile(dir / "b/render.json"));
  EXPECT_EQ(b["options"]["denoise"], false);
  EXPECT_EQ(b["options"]["skin"], "subsurface");
  EXPECT_EQ(b["options"]["spp"], 2);
  EXPECT_EQ(b["options"]["width"], 16);
}

TEST(RenderCommand, PlanCountsTheFramesOfAnArrayTask) {
  const fs::path log = fs::path(::testing::TempDir()) / "render_command_plan.log";
  ASSERT_EQ(RunProgram("render " + Score().string() +
                           " --preset test --frames 1-5 --chunk 2 --task 2 --plan -o x/b.%04d.exr",
                       log),
            0);
  const nlohmann::json plan = nlohmann::json::parse(testing::ReadFile(log));
  EXPECT_EQ(plan["frames"], 1);
  EXPECT_EQ(plan["folder"], "x");
}

}  // namespace
}  // namespace ph
