// Which frames a render job draws, when each one is in the piece, and where it is written.
#pragma once

#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ph::apps {

// The frames of a piece: frame n (from 1) shows t = start_s − lead_in_s + (n − 1) / fps, so
// that the first frame is lead_in_s before the motion starts and the last is at least tail_s
// after it ends: the first press and the last release are both seen.
struct FrameTiming {
  double start_s = 0;  // the motion's first key pose, s
  double end_s = 0;    // its last key pose, s
  double fps = 30;     // frames per second
  double lead_in_s = 0.5;
  double tail_s = 1.0;

  // The time frame n (1-based) shows, s.
  double Time(int frame) const { return start_s - lead_in_s + (frame - 1) / fps; }
  // Frames from the lead-in to the end of the tail: ceil((span + lead-in + tail) · fps) + 1.
  int FrameCount() const;
  // Seconds of the movie at which the performance's t = 0 plays: the delay to give a sound
  // track rendered from the performance so that each note sounds on the frame its key is down.
  double AudioOffsetS() const { return lead_in_s - start_s; }
};

// Parses "1-240", "1-10,20,30-40" (1-based, inclusive) into sorted, distinct frame numbers,
// each within 1..frame_count. Throws ph::Error quoting the bad token on a malformed list or a
// frame out of range. An empty spec means every frame.
std::vector<int> ParseFrameList(const std::string& spec, int frame_count);

// The frames of one Slurm array task: entries [task · chunk, (task + 1) · chunk) of `frames`,
// i.e. frames task·N+1 … (task+1)·N when `frames` is the whole piece; empty past the end.
// Throws ph::Error on a negative task or a chunk below 1.
std::vector<int> ChunkOfFrames(const std::vector<int>& frames, int task, int chunk);

// The frames of one job: ParseFrameList(spec, frame_count), and with chunk > 0 the chunk of
// array task `task`, or of $SLURM_ARRAY_TASK_ID when task < 0 (ph::Error when neither is
// given). `getenv` is replaceable for tests.
std::vector<int> JobFrames(const std::string& spec, int frame_count, int chunk, int task,
                           const std::function<const char*(const char*)>& getenv = std::getenv);

// An output pattern: "out/NAME/beauty.%04d.exr" (printf-style %d with an optional zero-padded
// width) or "out/NAME/beauty.####.exr" (the count of # is the zero-padded width). The EXR
// goes to the pattern, the PNG beside it with the extension .png.
class OutputPattern {
 public:
  // Throws ph::Error when the pattern has no frame number, more than one, or does not end in
  // .exr.
  explicit OutputPattern(const std::string& pattern);

  std::string ExrPath(int frame) const;
  std::string PngPath(int frame) const;
  // The folder of the frames (where render.json and performance.mid go); "." when none.
  std::string Folder() const;
  // The PNG file names as an ffmpeg image2 pattern relative to Folder(): "beauty.%04d.png".
  std::string PngFfmpegPattern() const;
  const std::string& pattern() const { return pattern_; }

 private:
  std::string pattern_;
  std::string head_, tail_;  // around the frame number, tail without the extension
  int width_ = 0;            // zero-padded digits (0: as few as needed)
};

// Render threads: $SLURM_CPUS_PER_TASK, else $OMP_NUM_THREADS, else every core; a positive
// `requested` (--threads) wins over all. `getenv` is replaceable for tests.
int DefaultThreadCount(int requested,
                       const std::function<const char*(const char*)>& getenv = std::getenv);

}  // namespace ph::apps
