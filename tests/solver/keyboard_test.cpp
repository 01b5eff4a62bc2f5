// Tests of the 88-key layout in frame K: known positions, the black-key pattern, no overlaps,
// strike points on their keys, and the dip about the hinge.
#include "solver/keyboard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ph::solver {
namespace {

constexpr double kW = 0.0235;  // white-key pitch, m
constexpr double kTol = 1e-12;

TEST(KeyboardTest, CountsAndKnownPositions) {
  const Keyboard kb;
  int white = 0, black = 0;
  for (const Key& k : kb.keys())
    (k.black ? black : white)++;
  EXPECT_EQ(white, 52);
  EXPECT_EQ(black, 36);
  // A0 is white key 0 in the slot [0, W], inset by half the 1 mm gap.
  EXPECT_NEAR(kb.key(21).front_x_min, 0.0005, kTol);
  EXPECT_NEAR(kb.key(21).centre_x, 0.5 * kW, kTol);
  EXPECT_EQ(kb.key(21).white_index, 0);
  // Middle C: white key 23, centre 23.5 W = 0.55225 m (shoulder_placement.h's midline).
  EXPECT_EQ(kb.key(60).white_index, 23);
  EXPECT_NEAR(kb.key(60).centre_x, 0.55225, kTol);
  // C8: the last white key, 51.5 W; it has no black neighbour, so no notch.
  EXPECT_EQ(kb.key(108).white_index, 51);
  EXPECT_NEAR(kb.key(108).centre_x, 51.5 * kW, kTol);
  EXPECT_EQ(kb.key(108).Outline().size(), 4u);
  // The octave is 7 W = 164.5 mm (anatomy.md §2.3: 164–165 mm).
  EXPECT_NEAR(kb.key(72).centre_x - kb.key(60).centre_x, 0.1645, kTol);
  // Front of the white tops at z = 0, y = 0 (frame K's origin at A0's front top edge).
  EXPECT_EQ(kb.key(21).front_z, 0.0);
  EXPECT_EQ(kb.key(21).top_y, 0.0);
}

TEST(KeyboardTest, BlackKeysFollowTheEqualBackSlots) {
  const Keyboard kb;
  const double c4_left = 23 * kW;
  // anatomy.md §2.3: C# 0.900 W, D# 2.100 W, F# 3.857 W, G# 5.000 W, A# 6.143 W.
  EXPECT_NEAR(kb.key(61).centre_x - c4_left, 0.9 * kW, kTol);
  EXPECT_NEAR(kb.key(63).centre_x - c4_left, 2.1 * kW, kTol);
  EXPECT_NEAR(kb.key(66).centre_x - c4_left, 27.0 / 7.0 * kW, kTol);
  EXPECT_NEAR(kb.key(68).centre_x - c4_left, 5.0 * kW, kTol);
  EXPECT_NEAR(kb.key(70).centre_x - c4_left, 43.0 / 7.0 * kW, kTol);
  EXPECT_NEAR(kb.key(61).centre_x - c4_left, 0.0212, 1e-4);  // 21.2 mm
  EXPECT_NEAR(kb.key(70).centre_x - c4_left, 0.1444, 1e-4);  // 144.4 mm
  // Non-uniform: C#–D# is 1.2 W apart, F#–G# and G#–A# 8/7 W, D#–F# wider than both.
  const double cd = kb.key(63).centre_x - kb.key(61).centre_x;
  const double fg = kb.key(68).centre_x - kb.key(66).centre_x;
  const double ga = kb.key(70).centre_x - kb.key(68).centre_x;
  EXPECT_NEAR(cd, 1.2 * kW, kTol);
  EXPECT_NEAR(fg, 8.0 / 7.0 * kW, kTol);
  EXPECT_NEAR(ga, fg, kTol);
  EXPECT_GT(kb.key(66).centre_x - kb.key(63).centre_x, cd + 0.5 * kW);
  // G# sits exactly on the G/A boundary; C# left of the C/D boundary, D# right of D/E.
  EXPECT_NEAR(kb.key(68).centre_x, kb.key(67).front_x_max + 0.0005, kTol);
  EXPECT_LT(kb.key(61).centre_x, kb.key(60).front_x_max);
  EXPECT_GT(kb.key(63).centre_x, kb.key(64).front_x_min);
  // A#0 (MIDI 22) is the lowest black key: 6.143 W from the left edge of C0's slot (−5 W).
  EXPECT_NEAR(kb.key(22).centre_x, (43.0 / 7.0 - 5) * kW, kTol);
  // Black keys are boxes 12.5 mm up, 95 mm long, ending at the white keys' hinge line.
  const Key& cs = kb.key(61);
  EXPECT_NEAR(cs.top_y, 0.0125, kTol);
  EXPECT_NEAR(cs.front_z - cs.back_z, 0.095, kTol);
  EXPECT_NEAR(cs.back_z, kb.key(60).back_z, kTol);
  EXPECT_NEAR(cs.front_x_max - cs.front_x_min, 0.0119, kTol);
}

// An axis-aligned rectangle of an outline: x ∈ [x0, x1], z ∈ [z0, z1].
struct Rect {
  double x0, x1, z0, z1;
};

std::vector<Rect> Rects(const Key& k) {
  std::vector<Rect> r = {{k.back_x_min, k.back_x_max, k.back_z, k.notch_z}};
  if (!k.black) r.push_back({k.front_x_min, k.front_x_max, k.notch_z, k.front_z});
  return r;
}

// The clearance between two rectangles (negative: they overlap by that much in both axes).
double Clearance(const Rect& a, const Rect& b) {
  const double dx = std::max(a.x0 - b.x1, b.x0 - a.x1);
  const double dz = std::max(a.z0 - b.z1, b.z0 - a.z1);
  return std::max(dx, dz);
}

TEST(KeyboardTest, NoTwoKeysOverlap) {
  const Keyboard kb;
  for (int a = kLowestPitch; a <= kHighestPitch; ++a) {
    for (int b = a + 1; b <= std::min(a + 4, kHighestPitch); ++b) {
      double clearance = 1;
      for (const Rect& ra : Rects(kb.key(a)))
        for (const Rect& rb : Rects(kb.key(b)))
          clearance = std::min(clearance, Clearance(ra, rb));
      EXPECT_GE(clearance, 0.001 - 1e-12) << a << " vs " << b;  // at least the 1 mm gap
    }
  }
  // The outline's corners match the two boxes: the white key C4 has one notch (C# at its
  // right), D4 two, and every polygon's signed area (seen from +y) equals the boxes' area.
  EXPECT_EQ(kb.key(60).Outline().size(), 6u);
  EXPECT_EQ(kb.key(62).Outline().size(), 8u);
  for (const Key& k : kb.keys()) {
    const auto poly = k.Outline();
    double area2 = 0;  // shoelace in (x, −z), which is counter-clockwise seen from +y
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const auto& p = poly[i];
      const auto& q = poly[(i + 1) % poly.size()];
      area2 += p.x() * (-q.y()) - q.x() * (-p.y());
    }
    double boxes = 0;
    for (const Rect& r : Rects(k))
      boxes += (r.x1 - r.x0) * (r.z1 - r.z0);
    EXPECT_NEAR(0.5 * area2, boxes, 1e-12) << k.pitch;
  }
}

TEST(KeyboardTest, StrikePointsLieOnTheirKeysTop) {
  const Keyboard kb;
  const std::vector<int> none;
  for (const Key& k : kb.keys()) {
    const std::vector<int> black_near = {k.pitch + 1, k.pitch - 1, k.pitch + 2, k.pitch - 2};
    for (int finger = 1; finger <= 5; ++finger) {
      for (const auto* context : {&none, &black_near}) {
        const Eigen::Vector3d p = kb.StrikePoint(k.pitch, {finger, *context});
        EXPECT_EQ(p.y(), k.top_y);
        EXPECT_TRUE(k.ContainsTop(p.x(), p.z())) << k.pitch << " finger " << finger;
        // Not inside any other key's outline.
        for (int other = std::max(kLowestPitch, k.pitch - 2);
             other <= std::min(kHighestPitch, k.pitch + 2); ++other) {
          if (other == k.pitch) continue;
          EXPECT_FALSE(kb.key(other).ContainsTop(p.x(), p.z()));
        }
      }
    }
  }
  // The rules: among black keys finger 3 strikes E4 on its narrow back part, the thumb in front
  // of the black keys, and both further back than without black keys around.
  const std::vector<int> around = {63, 66};
  const Eigen::Vector3d e_in = kb.StrikePoint(64, {3, around});
  const Eigen::Vector3d e_out = kb.StrikePoint(64, {3, none});
  const Eigen::Vector3d thumb_in = kb.StrikePoint(64, {1, around});
  const Eigen::Vector3d thumb_out = kb.StrikePoint(64, {1, none});
  EXPECT_LT(e_in.z(), kb.key(64).notch_z);
  EXPECT_NEAR(e_in.x(), 0.5 * (kb.key(64).back_x_min + kb.key(64).back_x_max), kTol);
  EXPECT_GT(e_out.z(), kb.key(64).notch_z);
  EXPECT_GT(thumb_in.z(), kb.key(64).notch_z);
  EXPECT_LT(thumb_in.z(), thumb_out.z());
  EXPECT_LT(e_out.z(), thumb_out.z());  // the thumb strikes nearer the front
  EXPECT_NEAR(e_out.z(), -0.030, kTol);
  // A hand stretched across an octave (Für Elise's left hand on E2–E3–G#3, 5-2-1) has its index
  // extended: on E3 it strikes in front of D#3, not between D#3 and F3; within a sixth (C3–G#3)
  // it still reaches in.
  const std::vector<int> stretch = {40, 56}, sixth = {48, 56};
  const Eigen::Vector3d e3_stretched = kb.StrikePoint(52, {2, stretch});
  const Eigen::Vector3d e3_in = kb.StrikePoint(52, {2, sixth});
  EXPECT_NEAR(e3_stretched.z(), kb.key(51).front_z + 0.010, kTol);
  EXPECT_NEAR(e3_stretched.x(), kb.key(52).centre_x, kTol);
  EXPECT_LT(e3_in.z(), kb.key(52).notch_z);
  EXPECT_NEAR(e3_in.x(), 0.5 * (kb.key(52).back_x_min + kb.key(52).back_x_max), kTol);
  // A 16 mm finger does not fit E4's back part (13.7 mm between D#4 and F4 less a gap each
  // side): it strikes the front part's centre line 10 mm in front of the black keys.
  KeyboardOptions wide;
  wide.finger_width_m = 0.016;
  const Keyboard kb_wide(wide);
  const Eigen::Vector3d e_wide = kb_wide.StrikePoint(64, {3, around});
  EXPECT_NEAR(e_wide.z(), kb_wide.key(63).front_z + 0.010, kTol);
  EXPECT_NEAR(e_wide.x(), kb_wide.key(64).centre_x, kTol);
  EXPECT_GT(e_wide.z(), kb_wide.key(64).notch_z);
  EXPECT_LT(e_wide.z(), e_out.z());
  // Only the two end keys' back parts fit it (A0 with one black neighbour at the keyboard's
  // edge, C8 with none); every other long finger stays in front of the black keys.
  std::vector<int> reach_in;
  for (const Key& k : kb_wide.keys()) {
    if (k.black) continue;
    const std::vector<int> near = {k.pitch + 1, k.pitch - 1};
    const Eigen::Vector3d p = kb_wide.StrikePoint(k.pitch, {3, near});
    EXPECT_TRUE(k.ContainsTop(p.x(), p.z())) << k.pitch;
    if (p.z() < k.notch_z) reach_in.push_back(k.pitch);
  }
  EXPECT_EQ(reach_in, (std::vector<int>{kLowestPitch, kHighestPitch}));
  // On a black key: 15 mm behind its front end for finger 2, 10 mm for the thumb.
  EXPECT_NEAR(kb.StrikePoint(61, {2, none}).z(), kb.key(61).front_z - 0.015, kTol);
  EXPECT_NEAR(kb.StrikePoint(61, {1, none}).z(), kb.key(61).front_z - 0.010, kTol);
}

TEST(KeyboardTest, AnOctaveChordsThumbStrikesAtTheFrontAndItsLittleFingerDeeper) {
  const Keyboard kb;
  // C4-E4-G4-C5 with 1-2-3-5: the thumb 5 mm behind C4's front edge, the little finger on C5
  // 30 mm, as deep as the long fingers (whose strike stays 30 mm).
  const std::vector<int> above_c4 = {64, 67, 72}, below_c5 = {60, 64, 67};
  const Eigen::Vector3d thumb = kb.StrikePoint(60, {1, above_c4, above_c4});
  const Eigen::Vector3d little = kb.StrikePoint(72, {5, below_c5, below_c5});
  EXPECT_NEAR(thumb.z(), -0.005, kTol);
  EXPECT_NEAR(thumb.x(), kb.key(60).centre_x, kTol);
  EXPECT_TRUE(kb.key(60).ContainsTop(thumb.x(), thumb.z()));
  EXPECT_NEAR(little.z(), -0.030, kTol);
  const std::vector<int> around_g4 = {60, 64, 72};
  EXPECT_NEAR(kb.StrikePoint(67, {3, around_g4, around_g4}).z(), -0.030, kTol);
  // Within a seventh (C4-E4-G4-B4) they strike as without a chord: 20 and 25 mm in.
  const std::vector<int> seventh = {64, 67, 71};
  EXPECT_NEAR(kb.StrikePoint(60, {1, seventh, seventh}).z(), -0.020, kTol);
  const std::vector<int> below_b4 = {60, 64, 67};
  EXPECT_NEAR(kb.StrikePoint(71, {5, below_b4, below_b4}).z(), -0.025, kTol);
  // A bare octave (C4-C5) moves neither: the fingers between are free to rise.
  const std::vector<int> c5 = {72}, c4 = {60};
  EXPECT_NEAR(kb.StrikePoint(60, {1, c5, c5}).z(), -0.020, kTol);
  EXPECT_NEAR(kb.StrikePoint(72, {5, c4, c4}).z(), -0.025, kTol);
  // The chord decides, not the neighbours in time: C5 a moment later leaves the thumb 20 mm in.
  const std::vector<int> third_and_fifth = {64, 67};
  EXPECT_NEAR(kb.StrikePoint(60, {1, above_c4, third_and_fifth}).z(), -0.020, kTol);
  // A thumb among black keys stays in front of them, octave or not (E4 under D#4 and F#4).
  const std::vector<int> black_octave = {63, 66, 76};
  EXPECT_NEAR(kb.StrikePoint(64, {1, black_octave, black_octave}).z(),
              kb.StrikePoint(64, {1, black_octave, {}}).z(), kTol);
  EXPECT_LT(kb.StrikePoint(64, {1, black_octave, black_octave}).z(), kb.key(64).notch_z + 0.01);
}

TEST(KeyboardTest, DipsRotateAboutTheHinge) {
  const Keyboard kb;
  for (int pitch : {21, 60, 61, 108}) {
    const Key& k = kb.key(pitch);
    const double dip = k.black ? 0.008 : 0.010;
    EXPECT_NEAR(k.dip_m, dip, kTol);
    const Eigen::Vector3d front(k.centre_x, k.top_y, k.front_z);
    const Eigen::Vector3d mid(k.centre_x, k.top_y, 0.5 * (k.front_z + k.back_z));
    const Eigen::Vector3d hinge(k.centre_x, k.top_y, k.back_z);
    EXPECT_NEAR(kb.PressedPoint(pitch, front).y(), k.top_y - dip, 1e-12);
    EXPECT_NEAR(kb.PressedPoint(pitch, mid).y(), k.top_y - 0.5 * dip, 1e-12);
    EXPECT_NEAR(kb.PressedPoint(pitch, hinge).y(), k.top_y, 1e-12);
    EXPECT_NEAR(kb.PressedPoint(pitch, front, 0.5).y(),
                k.top_y - std::sin(0.5 * k.max_angle_rad) * (k.front_z - k.back_z), 1e-12);
    EXPECT_NEAR(kb.PressedPoint(pitch, front, 0).y(), k.top_y, 1e-15);
    // A rotation keeps the distance to the hinge line.
    EXPECT_NEAR((kb.PressedPoint(pitch, front) - k.pivot_K).norm(), (front - k.pivot_K).norm(),
                1e-12);
  }
  // White: asin(10/150) ≈ 3.82°; black: asin(8/95).
  EXPECT_NEAR(kb.key(60).max_angle_rad, std::asin(0.010 / 0.150), 1e-12);
  EXPECT_NEAR(kb.key(61).max_angle_rad, std::asin(0.008 / 0.095), 1e-12);
  // y_key of a strike point: 30 mm behind the front of C4, 120 mm from the hinge.
  EXPECT_NEAR(kb.PressedHeight(60, {3, {}}), -0.010 * 120.0 / 150.0, 1e-12);
}

}  // namespace
}  // namespace ph::solver
