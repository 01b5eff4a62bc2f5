// Tests of the skin's contact with the keys: a point a little inside a key at rest moves to just
// outside its nearest face, and nothing else moves (a point deep in a key, a point in a key that
// is down, a point outside every key).
#include "scene/key_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ph::scene {
namespace {

using raytrace::Vec3;

const solver::Keyboard& Keys() {
  return solver::DefaultKeyboard();
}

Eigen::Vector3d ToEigen(const Vec3& v) {
  return {v.x, v.y, v.z};
}

// Inside the top-face prism of a key, the body KeyContact pushes skin out of.
bool InsideKey(const solver::Key& key, const Eigen::Vector3d& p) {
  return p.y() < key.top_y && p.y() > key.bottom_y && key.ContainsTop(p.x(), p.z());
}

int KeyContaining(const Eigen::Vector3d& p) {
  for (const solver::Key& key : Keys().keys())
    if (InsideKey(key, p)) return key.pitch - solver::kLowestPitch;
  return -1;
}

struct KeyContactTest : ::testing::Test {
  KeyContact contact{Keys()};
  std::array<double, solver::kNumKeys> rest{};
  const solver::Key& c4 = Keys().key(60);
  const solver::Key& cs4 = Keys().key(61);
};

TEST_F(KeyContactTest, ASideGrazingAWhiteKeyMovesToItsWall) {
  // 1 mm inside C4's treble side, 5 mm below its top, on the wide front part.
  std::vector<Vec3> p = {{static_cast<float>(c4.front_x_max - 0.001), -0.005f, -0.02f}};
  EXPECT_EQ(contact.Resolve(rest, 0.002, &p), 1);
  EXPECT_NEAR(p[0].x, c4.front_x_max, 2e-5);
  EXPECT_GT(p[0].x, c4.front_x_max);
  EXPECT_FLOAT_EQ(p[0].y, -0.005f);
  EXPECT_FLOAT_EQ(p[0].z, -0.02f);
  EXPECT_EQ(KeyContaining(ToEigen(p[0])), -1);
}

TEST_F(KeyContactTest, APadJustBelowATopRisesToIt) {
  std::vector<Vec3> p = {{static_cast<float>(c4.centre_x), -0.0008f, -0.03f}};
  EXPECT_EQ(contact.Resolve(rest, 0.002, &p), 1);
  EXPECT_NEAR(p[0].y, 0.0, 2e-5);
  EXPECT_GT(p[0].y, 0.0f);
  EXPECT_FLOAT_EQ(p[0].x, static_cast<float>(c4.centre_x));
}

TEST_F(KeyContactTest, ASideGrazingABlackKeyMovesOutOfItsTopFace) {
  // 0.5 mm inside C#4's bass side, 3 mm below its top.
  const double x = cs4.centre_x - 0.5 * cs4.top_width + 0.0005;
  std::vector<Vec3> p = {{static_cast<float>(x), static_cast<float>(cs4.top_y - 0.003), -0.08f}};
  EXPECT_EQ(contact.Resolve(rest, 0.002, &p), 1);
  EXPECT_NEAR(p[0].x, cs4.centre_x - 0.5 * cs4.top_width, 2e-5);
  EXPECT_EQ(KeyContaining(ToEigen(p[0])), -1);
}

TEST_F(KeyContactTest, DeepSkinKeysThatAreDownAndFreeSpaceStayPut) {
  const std::vector<Vec3> before = {
      {static_cast<float>(c4.centre_x), -0.005f, -0.03f},   // 5 mm below C4's top, mid-key
      {static_cast<float>(c4.centre_x), -0.0008f, -0.03f},  // C4 is down in the second call
      {static_cast<float>(c4.centre_x), 0.004f, -0.03f},    // above C4
      {static_cast<float>(c4.centre_x), -0.005f, 0.01f},    // in front of the keys
  };
  std::vector<Vec3> p = before;
  EXPECT_EQ(contact.Resolve(rest, 0.002, &p), 1);  // the second point only
  EXPECT_FLOAT_EQ(p[0].y, before[0].y);
  EXPECT_NE(p[1].y, before[1].y);
  std::array<double, solver::kNumKeys> c4_down{};
  c4_down[60 - solver::kLowestPitch] = 0.3;
  p = before;
  EXPECT_EQ(contact.Resolve(c4_down, 0.002, &p), 0);
  p = before;
  EXPECT_EQ(contact.Resolve(rest, 0.0, &p), 0);
}

// Random points over an octave: a moved point moved at most the limit and is in no key at rest;
// a point left inside a key has no way out within the limit along the top's normal, the walls'
// or the front's, or diagonally in plan (which would bound its nearest face's distance).
TEST_F(KeyContactTest, EveryPointThatMovesLeavesEveryKeyAndNoShallowPointStays) {
  std::mt19937 rng(5);
  const double x0 = Keys().key(59).front_x_min, x1 = Keys().key(72).front_x_max;
  std::uniform_real_distribution<double> ux(x0, x1), uy(-0.024, 0.014), uz(-0.155, 0.003);
  std::vector<Vec3> p(20000);
  for (Vec3& v : p)
    v = {static_cast<float>(ux(rng)), static_cast<float>(uy(rng)), static_cast<float>(uz(rng))};
  const std::vector<Vec3> before = p;
  constexpr double kLimit = 0.002;
  const int moved = contact.Resolve(rest, kLimit, &p);
  int counted = 0, left_inside = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d a = ToEigen(before[i]), b = ToEigen(p[i]);
    if (a != b) {
      ++counted;
      EXPECT_LE((b - a).norm(), kLimit + 2e-5) << i;
      EXPECT_EQ(KeyContaining(b), -1) << i;
      continue;
    }
    if (KeyContaining(a) < 0) continue;
    ++left_inside;
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
          Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(M_SQRT1_2, 0, M_SQRT1_2),
          Eigen::Vector3d(-M_SQRT1_2, 0, M_SQRT1_2), Eigen::Vector3d(M_SQRT1_2, 0, -M_SQRT1_2),
          Eigen::Vector3d(-M_SQRT1_2, 0, -M_SQRT1_2)}) {
      const Eigen::Vector3d q = a + 0.999 * kLimit * d;
      EXPECT_EQ(KeyContaining(q), KeyContaining(a)) << i << " could leave along " << d.transpose();
    }
  }
  EXPECT_EQ(moved, counted);
  // The sample reaches both kinds of point.
  EXPECT_GT(moved, 500);
  EXPECT_GT(left_inside, 500);
}

}  // namespace
}  // namespace ph::scene
