// SIGKILL at any moment leaves no truncated frame, and the rerun finishes with the bytes of an
// uninterrupted run: the tiny-scene job (render_job_driver) in a child process, killed and
// resumed until done.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "tests/test_util.h"

namespace ph::apps {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 8;

pid_t StartDriver(const fs::path& dir) {
  const std::string pattern = (dir / "beauty.%04d.exr").string();
  const std::string frames = std::to_string(kFrames);
  const pid_t pid = fork();
  if (pid == 0) {
    // The child's progress lines would only clutter the test's output.
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDERR_FILENO);
    const char* args[] = {
        PH_RENDER_JOB_DRIVER, "render", "tiny", "--frame-count", frames.c_str(), "-o",
        pattern.c_str(),      "--spp",  "1",    "--resolution",  "320x180",      nullptr};
    execv(args[0], const_cast<char* const*>(args));
    _exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = ph::testing::ReadFile(e.path());
  return files;
}

// Waits until `count` frames are complete (their PNGs exist) or the child exits.
void WaitForFrames(const fs::path& dir, int count, pid_t child) {
  for (int polls = 0; polls < 20000; ++polls) {
    int complete = 0;
    for (int n = 1; n <= kFrames; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "beauty.%04d.png", n);
      complete += fs::exists(dir / name);
    }
    if (complete >= count || waitpid(child, nullptr, WNOHANG) == child) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(RenderJobKill, KilledAndResumedRunsEndWithTheBytesOfAnUninterruptedRun) {
  const fs::path base = fs::path(::testing::TempDir()) / "render_job_kill_test";
  fs::remove_all(base);
  const fs::path clean = base / "clean", killed = base / "killed";
  fs::create_directories(clean);
  fs::create_directories(killed);

  const auto start = std::chrono::steady_clock::now();
  const int status = Wait(StartDriver(clean));
  // The time of one frame, only to spread the kills over a frame's render and its writes.
  const auto per_frame = (std::chrono::steady_clock::now() - start) / kFrames;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the clean run failed";
  const auto reference = Contents(clean);
  ASSERT_EQ(reference.size(), 2u * kFrames + 1);  // and render.json

  // Kill after the first frame appears, then again one frame further on each rerun, a growing
  // fraction of a frame's time later, so that kills land inside renders and inside writes.
  int kills = 0, temporaries = 0;
  for (int round = 1; round < kFrames; ++round) {
    const pid_t child = StartDriver(killed);
    WaitForFrames(killed, round, child);
    std::this_thread::sleep_for(per_frame * (round - 1) / (kFrames - 1));
    kills += kill(child, SIGKILL) == 0;
    Wait(child);
    // Whatever is under a frame's own name is complete: byte for byte the clean run's.
    for (const auto& [name, bytes] : Contents(killed)) {
      if (name[0] == '.') {  // a temporary the next run removes: the kill hit a write
        ++temporaries;
        continue;
      }
      ASSERT_TRUE(reference.count(name)) << name;
      EXPECT_TRUE(bytes == reference.at(name))
          << name << " is truncated or differs (round " << round << ")";
    }
  }
  EXPECT_GE(kills, 1);
  std::printf("%d kills, %d temporaries left by them\n", kills, temporaries);
  const int last = Wait(StartDriver(killed));
  ASSERT_TRUE(WIFEXITED(last) && WEXITSTATUS(last) == 0) << "the resumed run failed";
  const auto resumed = Contents(killed);
  ASSERT_EQ(resumed.size(), reference.size()) << "leftover temporaries or missing frames";
  for (const auto& [name, bytes] : reference) {
    ASSERT_TRUE(resumed.count(name)) << name;
    EXPECT_TRUE(resumed.at(name) == bytes) << name << " differs from the uninterrupted run";
  }
  fs::remove_all(base);
}

}  // namespace
}  // namespace ph::apps
