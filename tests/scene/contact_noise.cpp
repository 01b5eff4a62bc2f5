// A tool (not a test): how far scene_frame_test's contact count moves when nothing that should
// matter changes. scene_contact_noise [--frames] [--offsets M,M,...] [SCORE...] plays each bundled
// score (default: the five of the test) as the test does, once per offset with both shoulders moved
// along x by that many metres (default 0, ±1 nm, ±1 µm), and prints per run the frames (30 fps)
// with skin more than 0.5 mm inside an unplayed key, those of fingers playing nothing, the
// deepest, the arm snaps and the finger flips (MotionMetrics at 60 fps) and the frames with the
// hands' capsules more than 2 mm inside each other (and the deepest); then per score the mean
// and the range.
// The key-pose solver is warm-started pose after pose, so a nanometre can send it down another
// path: judge a solver change on the mean over the offsets, not on the offset 0 the test sees.
// With --frames it also lists, per run, each frame with skin in an unplayed key and per arm
// there: the key and the bone of its deepest vertex (named by the joint whose frame carries it:
// thumb_ip_flexion is the thumb's distal phalanx), how deep, and how many vertices are in.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/frame_builder.h"
#include "solver/hand_clearance.h"
#include "solver/motion_metrics.h"
#include "tests/scene/library_contact.h"

namespace {

using namespace ph;

struct Run {
  int frames = 0, free_frames = 0;
  double deepest_mm = 0, free_deepest_mm = 0;  // the latter of the fingers playing nothing
  int hands_frames = 0;  // the hands' capsules more than 2 mm inside each other
  double hands_mm = 0;
  long arm_snaps = 0;
  long finger_flips = 0;
};

Run Measure(const std::string& score, double offset_m, bool list_frames) {
  const auto piece = scene::test_library::LoadPiece(score, offset_m);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  const solver::Motion& motion = piece->built->motion;
  const scene::FrameBuilderOptions options;
  scene::FrameBuilder builder(motion, piece->left(), piece->right(), keyboard, options);
  const solver::HandClearance left_clearance(piece->left(), keyboard),
      right_clearance(piece->right(), keyboard);
  Run run;
  for (double t = motion.start_s(); t <= motion.end_s(); t += 1.0 / 30) {
    builder.Build(t);
    bool any = false, free = false;
    for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
      const scene::ArmFrame& arm = builder.arm(side);
      const std::vector<uint8_t>& bones = builder.meshes(side).skin.bone_hint;
      const scores::Hand hand =
          side == solver::Side::kLeft ? scores::Hand::kLeft : scores::Hand::kRight;
      int inside = 0, deepest_pitch = 0, deepest_bone = 0;
      double deepest = -1;
      for (size_t i = 0; i < arm.skin_positions.size(); ++i) {
        const solver::Key* key = nullptr;
        const double d = scene::test_library::DepthInUnplayedKey(arm.skin_positions[i], keyboard,
                                                                 builder.key_depressions(),
                                                                 piece->performance, t, &key);
        if (key == nullptr) continue;
        any = true;
        ++inside;
        if (d > deepest) {
          deepest = d;
          deepest_pitch = key->pitch;
          deepest_bone = bones[i];
        }
        run.deepest_mm = std::max(run.deepest_mm, 1e3 * d);
        const int digit = scene::test_library::DigitOfBone(bones[i]);
        if (digit > 0 && scene::test_library::FingerFree(piece->performance, hand, digit, t)) {
          free = true;
          run.free_deepest_mm = std::max(run.free_deepest_mm, 1e3 * d);
        }
      }
      if (list_frames && inside > 0) {
        const int digit = scene::test_library::DigitOfBone(deepest_bone);
        const bool idle =
            digit > 0 && scene::test_library::FingerFree(piece->performance, hand, digit, t);
        const std::string bone = deepest_bone < solver::kNumJoints
                                     ? std::string(solver::kJointNames[deepest_bone])
                                     : std::string("shoulder base");
        std::printf("  %.3f s %s: key %d, %s%s, %.1f mm deep, %d vertices\n", t,
                    side == solver::Side::kLeft ? "left" : "right", deepest_pitch, bone.c_str(),
                    idle ? " (playing nothing)" : "", 1e3 * deepest, inside);
      }
    }
    run.frames += any;
    run.free_frames += free;
    const double hands_mm =
        1e3 * left_clearance.HandsDepth(builder.arm(solver::Side::kLeft).q, right_clearance,
                                        builder.arm(solver::Side::kRight).q);
    run.hands_frames += hands_mm > 2;
    run.hands_mm = std::max(run.hands_mm, hands_mm);
  }
  const solver::MotionMetrics metrics = solver::ComputeMotionMetrics(
      motion, piece->performance.notes, piece->left(), piece->right(), keyboard);
  run.arm_snaps = metrics.arm_snaps;
  run.finger_flips = metrics.finger_flips;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> offsets = {0, 1e-9, -1e-9, 1e-6, -1e-6};
  std::vector<std::string> scores;
  bool list_frames = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames") {
      list_frames = true;
    } else if (arg == "--offsets" && i + 1 < argc) {
      offsets.clear();
      std::string list = argv[++i];
      for (size_t start = 0; start <= list.size();) {
        const size_t comma = std::min(list.find(',', start), list.size());
        char* end = nullptr;
        const std::string item = list.substr(start, comma - start);
        offsets.push_back(std::strtod(item.c_str(), &end));
        if (item.empty() || *end != '\0' || !(std::abs(offsets.back()) < 0.01)) {
          std::fprintf(stderr,
                       "scene_contact_noise: --offsets: '%s' is not a metre offset under "
                       "1 cm\n",
                       item.c_str());
          return 2;
        }
        start = comma + 1;
      }
    } else if (arg.rfind("-", 0) == 0) {
      std::fprintf(stderr,
                   "usage: scene_contact_noise [--frames] [--offsets M,M,...] [SCORE...]\n");
      return 2;
    } else {
      scores.push_back(arg);
    }
  }
  if (scores.empty())
    scores = {"fur_elise", "k545_opening", "chord_progression", "c_major_scale", "thumb_under"};
  try {
    for (const std::string& score : scores) {
      std::vector<Run> runs;
      for (double offset : offsets) {
        runs.push_back(Measure(score, offset, list_frames));
        const Run& r = runs.back();
        std::printf(
            "%s %+g m: %d frames (fingers playing nothing %d, deepest %.2f mm), deepest %.2f "
            "mm, %ld arm snaps, %ld finger flips, hands inside each other %d frames (deepest "
            "%.1f mm)\n",
            score.c_str(), offset, r.frames, r.free_frames, r.free_deepest_mm, r.deepest_mm,
            r.arm_snaps, r.finger_flips, r.hands_frames, r.hands_mm);
        std::fflush(stdout);
      }
      const auto stat = [&](auto field) {
        double sum = 0, lo = 1e300, hi = -1e300;
        for (const Run& r : runs) {
          const double v = field(r);
          sum += v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        char text[64];
        std::snprintf(text, sizeof text, "%.1f (%.4g–%.4g)", sum / runs.size(), lo, hi);
        return std::string(text);
      };
      std::printf(
          "%s mean over %zu offsets: %s frames, %s free (deepest %s mm), deepest %s mm, %s arm "
          "snaps, %s finger flips, hands inside each other %s frames (deepest %s mm)\n",
          score.c_str(), runs.size(), stat([](const Run& r) { return r.frames; }).c_str(),
          stat([](const Run& r) { return r.free_frames; }).c_str(),
          stat([](const Run& r) { return r.free_deepest_mm; }).c_str(),
          stat([](const Run& r) { return r.deepest_mm; }).c_str(),
          stat([](const Run& r) { return static_cast<double>(r.arm_snaps); }).c_str(),
          stat([](const Run& r) { return static_cast<double>(r.finger_flips); }).c_str(),
          stat([](const Run& r) { return r.hands_frames; }).c_str(),
          stat([](const Run& r) { return r.hands_mm; }).c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "scene_contact_noise: %s\n", e.what());
    return 1;
  }
  return 0;
}
