// Frame lists, Slurm chunks, output patterns, frame times and thread counts.
#include "apps/frame_spec.h"

#include <gtest/gtest.h>

#include <map>
#include <thread>

#include "core/error.h"

namespace ph::apps {
namespace {

std::string ErrorOf(const std::string& spec, int count) {
  try {
    ParseFrameList(spec, count);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FrameList, RangesAndSinglesAreSortedAndDistinct) {
  EXPECT_EQ(ParseFrameList("1-4", 10), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(ParseFrameList("1-3,7, 5-6,2", 10), (std::vector<int>{1, 2, 3, 5, 6, 7}));
  EXPECT_EQ(ParseFrameList("10", 10), (std::vector<int>{10}));
  EXPECT_EQ(ParseFrameList("", 3), (std::vector<int>{1, 2, 3}));
}

TEST(FrameList, BadTokensAreNamedInTheError) {
  EXPECT_NE(ErrorOf("1-3,x", 10).find("'x'"), std::string::npos);
  EXPECT_NE(ErrorOf("0-3", 10).find("'0-3'"), std::string::npos);
  EXPECT_NE(ErrorOf("5-2", 10).find("'5-2'"), std::string::npos);
  EXPECT_NE(ErrorOf("1-", 10).find("'1-'"), std::string::npos);
  EXPECT_NE(ErrorOf("1,,2", 10).find("''"), std::string::npos);
  EXPECT_NE(ErrorOf("3-2a", 10).find("'3-2a'"), std::string::npos);
  const std::string past = ErrorOf("1-5,9-11", 10);
  EXPECT_NE(past.find("'9-11'"), std::string::npos);
  EXPECT_NE(past.find("(10)"), std::string::npos);
}

TEST(FrameList, SlurmChunksCoverEveryFrameExactlyOnce) {
  const std::vector<int> all = ParseFrameList("", 23);
  std::map<int, int> seen;
  for (int task = 0; task < 5; ++task)
    for (int f : ChunkOfFrames(all, task, 5))
      ++seen[f];
  ASSERT_EQ(seen.size(), 23u);
  for (const auto& [f, n] : seen)
    EXPECT_EQ(n, 1) << "frame " << f;
  // Task 1 of chunks of 5: frames 6..10; the last task is clipped; past the end is empty.
  EXPECT_EQ(ChunkOfFrames(all, 1, 5), (std::vector<int>{6, 7, 8, 9, 10}));
  EXPECT_EQ(ChunkOfFrames(all, 4, 5), (std::vector<int>{21, 22, 23}));
  EXPECT_TRUE(ChunkOfFrames(all, 5, 5).empty());
  // Of a selection, the chunk counts entries of the selection.
  EXPECT_EQ(ChunkOfFrames(ParseFrameList("2,4,6,8", 10), 1, 3), (std::vector<int>{8}));
  EXPECT_THROW(ChunkOfFrames(all, -1, 5), Error);
  EXPECT_THROW(ChunkOfFrames(all, 0, 0), Error);
}

TEST(FrameList, JobFramesTakeTheArrayTaskFromTheFlagOrSlurm) {
  std::map<std::string, std::string> env;
  auto getenv = [&](const char* name) -> const char* {
    auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_EQ(JobFrames("", 10, 0, -1, getenv).size(), 10u);
  EXPECT_THROW(JobFrames("", 10, 4, -1, getenv), Error);
  env["SLURM_ARRAY_TASK_ID"] = "0";
  EXPECT_EQ(JobFrames("", 10, 4, -1, getenv), (std::vector<int>{1, 2, 3, 4}));
  env["SLURM_ARRAY_TASK_ID"] = "2";
  EXPECT_EQ(JobFrames("", 10, 4, -1, getenv), (std::vector<int>{9, 10}));
  EXPECT_EQ(JobFrames("3-10", 10, 4, 1, getenv), (std::vector<int>{7, 8, 9, 10}));
  env["SLURM_ARRAY_TASK_ID"] = "x";
  EXPECT_THROW(JobFrames("", 10, 4, -1, getenv), Error);
}

TEST(OutputPattern, PrintfAndHashPatternsPadTheFrameNumber) {
  const OutputPattern p("out/fur/beauty.%04d.exr");
  EXPECT_EQ(p.ExrPath(7), "out/fur/beauty.0007.exr");
  EXPECT_EQ(p.PngPath(12345), "out/fur/beauty.12345.png");
  EXPECT_EQ(p.Folder(), "out/fur");
  EXPECT_EQ(p.PngFfmpegPattern(), "beauty.%04d.png");
  const OutputPattern h("out/x/f_######_v1.exr");
  EXPECT_EQ(h.ExrPath(42), "out/x/f_000042_v1.exr");
  EXPECT_EQ(h.PngFfmpegPattern(), "f_%06d_v1.png");
  const OutputPattern bare("frame%d.exr");
  EXPECT_EQ(bare.ExrPath(3), "frame3.exr");
  EXPECT_EQ(bare.Folder(), ".");
  EXPECT_EQ(bare.PngFfmpegPattern(), "frame%d.png");
}

TEST(OutputPattern, PatternsWithoutOneFrameNumberOrExrAreErrors) {
  EXPECT_THROW(OutputPattern("out/beauty.exr"), Error);
  EXPECT_THROW(OutputPattern("out/beauty.%04d.png"), Error);
  EXPECT_THROW(OutputPattern("out/beauty.%04d.%04d.exr"), Error);
  EXPECT_THROW(OutputPattern("out/beauty.%04s.exr"), Error);
  EXPECT_THROW(OutputPattern("out/##/beauty.exr"), Error);
  EXPECT_THROW(OutputPattern("out/b.####.#.exr"), Error);
}

TEST(FrameTiming, LeadInAndTailFrameTheMotion) {
  FrameTiming t;
  t.start_s = -0.1;  // a pre-keying frame before the first onset at 0
  t.end_s = 2.0;
  t.fps = 30;
  t.lead_in_s = 0.5;
  t.tail_s = 1.0;
  EXPECT_DOUBLE_EQ(t.Time(1), -0.6);
  EXPECT_DOUBLE_EQ(t.Time(31), 0.4);
  // 3.6 s from the first to the last frame at 30 fps: 108 intervals, 109 frames.
  EXPECT_EQ(t.FrameCount(), 109);
  EXPECT_NEAR(t.Time(t.FrameCount()), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.AudioOffsetS(), 0.6);
  t.tail_s = 1.01;
  EXPECT_EQ(t.FrameCount(), 110);
}

TEST(Threads, FlagThenSlurmThenOpenMpThenEveryCore) {
  std::map<std::string, std::string> env;
  auto getenv = [&](const char* name) -> const char* {
    auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(DefaultThreadCount(0, getenv), cores);
  env["OMP_NUM_THREADS"] = "3,2";
  EXPECT_EQ(DefaultThreadCount(0, getenv), 3);
  env["SLURM_CPUS_PER_TASK"] = "5";
  EXPECT_EQ(DefaultThreadCount(0, getenv), 5);
  EXPECT_EQ(DefaultThreadCount(7, getenv), 7);
  env["SLURM_CPUS_PER_TASK"] = "junk";
  EXPECT_EQ(DefaultThreadCount(0, getenv), 3);
}

}  // namespace
}  // namespace ph::apps
