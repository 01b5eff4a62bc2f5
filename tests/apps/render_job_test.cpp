// The render job's frame loop on the tiny scene: resume, overwrite, failures, progress, metadata.
#include "apps/render_job.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/apps/tiny_scene.h"
#include "tests/test_util.h"

namespace ph::apps {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("render_job_test_" + name);
  fs::remove_all(dir);
  return dir;
}

RenderJobOptions Quiet(int count) {
  RenderJobOptions o;
  o.frames = ParseFrameList("", count);
  o.progress = ProgressFormat::kQuiet;
  return o;
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RenderJob, ARerunSkipsCompleteFramesAndRedrawsHalfFinishedOnes) {
  const fs::path dir = FreshDir("resume");
  const OutputPattern out((dir / "beauty.%04d.exr").string());
  std::vector<int> drawn;
  auto render = [&](const FrameTask& t) {
    drawn.push_back(t.frame);
    testing::RenderTinyFrame(t);
  };
  RenderJobResult r = RunRenderJob(out, Quiet(3), render);
  EXPECT_EQ(r.rendered, 3);
  EXPECT_EQ(drawn, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(Names(dir),
            (std::vector<std::string>{"beauty.0001.exr", "beauty.0001.png", "beauty.0002.exr",
                                      "beauty.0002.png", "beauty.0003.exr", "beauty.0003.png"}));
  const std::string png2 = ph::testing::ReadFile(out.PngPath(2));
  // Frame 2 lost its PNG (killed between the two files), and a killed run left a temporary.
  fs::remove(out.PngPath(2));
  std::ofstream(dir / ".beauty.0003.tmp999999.exr") << "truncated";
  std::ofstream(dir / "..beauty.0001.tmp12.tmp12.png") << "a staged image's temporary";
  std::ofstream(dir / ".unrelated.tmp1.exr") << "someone else's";
  drawn.clear();
  r = RunRenderJob(out, Quiet(3), render);
  EXPECT_EQ(r.rendered, 1);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(drawn, (std::vector<int>{2}));
  EXPECT_EQ(ph::testing::ReadFile(out.PngPath(2)), png2);
  EXPECT_FALSE(fs::exists(dir / ".beauty.0003.tmp999999.exr"));
  EXPECT_FALSE(fs::exists(dir / "..beauty.0001.tmp12.tmp12.png"));
  EXPECT_TRUE(fs::exists(dir / ".unrelated.tmp1.exr"));
  // --overwrite redraws everything.
  RenderJobOptions o = Quiet(3);
  o.overwrite = true;
  drawn.clear();
  r = RunRenderJob(out, o, render);
  EXPECT_EQ(drawn, (std::vector<int>{1, 2, 3}));
}

TEST(RenderJob, AFailingFrameStopsTheRunNamesTheFrameAndLeavesNoPartialFile) {
  const fs::path dir = FreshDir("fail");
  const OutputPattern out((dir / "f.####.exr").string());
  std::vector<int> drawn;
  // Frame 2's writer fails half way, as a full disk would: some bytes, then an error.
  auto render = [&](const FrameTask& t) {
    drawn.push_back(t.frame);
    if (t.frame == 2) {
      WriteAtomically(t.exr_path, [](const fs::path& tmp) {
        std::ofstream(tmp) << "half an EXR";
        throw Error(tmp.string() + ": No space left on device");
      });
    }
    testing::RenderTinyFrame(t);
  };
  RenderJobOptions o = Quiet(4);
  o.timing.fps = 10;
  try {
    RunRenderJob(out, o, render);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 (t = -0.400 s)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_EQ(drawn, (std::vector<int>{1, 2}));
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"f.0001.exr", "f.0001.png"}));
}

TEST(RenderJob, UnwritableOutputFolderIsAnErrorBeforeAnyFrame) {
  const fs::path dir = FreshDir("unwritable");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  int calls = 0;
  auto render = [&](const FrameTask&) { ++calls; };
  EXPECT_THROW(
      RunRenderJob(OutputPattern((dir / "file/sub/b.%04d.exr").string()), Quiet(2), render), Error);
  EXPECT_EQ(calls, 0);
}

TEST(RenderJob, JsonProgressIsOneObjectAFrame) {
  const fs::path dir = FreshDir("json");
  const OutputPattern out((dir / "b.%04d.exr").string());
  RenderJobOptions o = Quiet(3);
  o.frames = {2, 3};
  o.progress = ProgressFormat::kJson;
  double now = 0;
  o.clock = [&] { return now; };
  const fs::path log = dir.string() + ".jsonl";
  o.json_out = std::fopen(log.c_str(), "w");
  ASSERT_NE(o.json_out, nullptr);
  RunRenderJob(out, o, [&](const FrameTask& t) {
    now += 2.0;  // every frame "takes" two seconds
    testing::RenderTinyFrame(t);
  });
  std::fclose(o.json_out);
  EXPECT_EQ(ph::testing::ReadFile(log),
            "{\"frame\": 2, \"time\": -0.466667, \"seconds\": 2.000, \"eta\": 2.000, \"done\": 1, "
            "\"total\": 2}\n"
            "{\"frame\": 3, \"time\": -0.433333, \"seconds\": 2.000, \"eta\": 0.000, \"done\": 2, "
            "\"total\": 2}\n");
  EXPECT_EQ(ParseProgressFormat("json"), ProgressFormat::kJson);
  EXPECT_THROW(ParseProgressFormat("xml"), Error);
}

TEST(RenderJob, EveryExrCarriesItsFrameTimeAndSettingsButNotTheRenderTime) {
  const fs::path dir = FreshDir("meta");
  const OutputPattern out((dir / "b.%04d.exr").string());
  RenderJobOptions o = Quiet(5);
  o.frames = {4};
  RunRenderJob(out, o, [](const FrameTask& t) { testing::RenderTinyFrame(t); });
  auto in = OIIO::ImageInput::open(out.ExrPath(4));
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.get_int_attribute("pianohands:frame"), 4);
  const OIIO::ParamValue* time = spec.find_attribute("pianohands:timeSeconds");
  ASSERT_NE(time, nullptr);
  EXPECT_DOUBLE_EQ(time->get<double>(), -0.5 + 3 / 30.0);
  EXPECT_EQ(spec.get_string_attribute("pianohands:resolution"), "32x18");
  EXPECT_EQ(spec.find_attribute("pianohands:renderTimeSeconds"), nullptr);
}

// The pipelined job: each frame's finish runs after its render, one finish at a time and in
// frame order, and the files are those of the plain job.
TEST(RenderJob, PipelinedFinishesRunInOrderOneAtATimeAndWriteTheSameFiles) {
  const fs::path plain_dir = FreshDir("plain"), piped_dir = FreshDir("piped");
  const OutputPattern plain((plain_dir / "b.%04d.exr").string());
  const OutputPattern piped((piped_dir / "b.%04d.exr").string());
  RunRenderJob(plain, Quiet(4), [](const FrameTask& t) { testing::RenderTinyFrame(t); });

  std::mutex mutex;
  std::vector<std::string> events;
  int running = 0, most_running = 0;
  auto log = [&](const std::string& e) {
    std::lock_guard<std::mutex> lock(mutex);
    events.push_back(e);
  };
  const RenderJobResult r = RunPipelinedRenderJob(piped, Quiet(4), [&](const FrameTask& t) {
    log("render " + std::to_string(t.frame));
    return FrameFinish([&, t] {
      {
        std::lock_guard<std::mutex> lock(mutex);
        most_running = std::max(most_running, ++running);
        events.push_back("finish " + std::to_string(t.frame));
      }
      testing::RenderTinyFrame(t);
      std::lock_guard<std::mutex> lock(mutex);
      --running;
    });
  });
  EXPECT_EQ(r.rendered, 4);
  EXPECT_EQ(most_running, 1);
  // Frame n's finish comes after its render and before frame n + 1's finish; frame n + 2 is not
  // rendered before frame n's finish has started.
  auto at = [&](const std::string& e) {
    return std::find(events.begin(), events.end(), e) - events.begin();
  };
  ASSERT_EQ(events.size(), 8u);
  for (int n = 1; n <= 4; ++n) {
    SCOPED_TRACE(n);
    EXPECT_LT(at("render " + std::to_string(n)), at("finish " + std::to_string(n)));
    if (n < 4) {
      EXPECT_LT(at("finish " + std::to_string(n)), at("finish " + std::to_string(n + 1)));
    }
    if (n < 3) {
      EXPECT_LT(at("finish " + std::to_string(n)), at("render " + std::to_string(n + 2)));
    }
  }
  EXPECT_EQ(Names(piped_dir), Names(plain_dir));
  for (int n = 1; n <= 4; ++n) {
    EXPECT_EQ(ph::testing::ReadFile(piped.ExrPath(n)), ph::testing::ReadFile(plain.ExrPath(n)));
    EXPECT_EQ(ph::testing::ReadFile(piped.PngPath(n)), ph::testing::ReadFile(plain.PngPath(n)));
  }
}

TEST(RenderJob, APipelinedFinishThatFailsStopsTheRunAndNamesItsFrame) {
  const fs::path dir = FreshDir("piped_fail");
  const OutputPattern out((dir / "f.%04d.exr").string());
  std::vector<int> drawn;
  RenderJobOptions o = Quiet(5);
  o.timing.fps = 10;
  try {
    RunPipelinedRenderJob(out, o, [&](const FrameTask& t) {
      drawn.push_back(t.frame);
      return FrameFinish([t] {
        if (t.frame == 2) throw Error("No space left on device");
        testing::RenderTinyFrame(t);
      });
    });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 (t = -0.400 s): No space left"),
              std::string::npos)
        << e.what();
  }
  // Frame 3 rendered while frame 2 finished; its finish never started.
  EXPECT_EQ(drawn, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"f.0001.exr", "f.0001.png"}));

  // When a render fails while the frame before fails to finish, the earlier frame is named.
  try {
    RunPipelinedRenderJob(out, o, [&](const FrameTask& t) -> FrameFinish {
      if (t.frame == 3) throw Error("render failed");
      return [t] {
        if (t.frame == 2) throw Error("write failed");
      };
    });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 (t = -0.400 s): write failed"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ph::apps
