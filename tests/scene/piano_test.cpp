// Tests of the piano: key hinge transforms against the keyboard's PressedPoint, prototypes and
// instances, closed key meshes inside their outlines with the gaps kept, and the case clear of
// the keys.
#include "scene/piano.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "core/error.h"
#include "scene/key_mesh.h"
#include "scene/studio.h"

namespace ph::scene {
namespace {

using raytrace::Transform;
using raytrace::Vec3;
using solver::Key;

Eigen::Vector3d ToEigen(const Vec3& v) {
  return {v.x, v.y, v.z};
}
Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

struct PianoFixture : ::testing::Test {
  raytrace::Scene scene;
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  PianoOptions options;
  Piano piano{keyboard, options, Transform(), &scene};
};

// The mesh of a key at rest in K (m).
std::vector<Eigen::Vector3d> RestVertices(const Piano& piano, int pitch) {
  std::vector<Eigen::Vector3d> out;
  const Transform X = piano.KeyTransform(pitch, 0);
  for (const Vec3& p : piano.KeyMesh(pitch).positions)
    out.push_back(ToEigen(X.Point(p)));
  return out;
}

// The distance in the (x, z) plane from a point to a key's footprint (the union of its front
// and back boxes; a black key's base box), 0 inside.
double DistanceToFootprint(const Key& k, double x, double z) {
  auto box = [&](double x0, double x1, double z0, double z1) {
    const double dx = std::max({x0 - x, 0.0, x - x1});
    const double dz = std::max({z0 - z, 0.0, z - z1});
    return std::hypot(dx, dz);
  };
  return std::min(box(k.front_x_min, k.front_x_max, k.notch_z, k.front_z),
                  box(k.back_x_min, k.back_x_max, k.back_z, k.notch_z));
}

TEST_F(PianoFixture, RestTransformPlacesThePrototypeAtItsAnchor) {
  for (const Key& k : keyboard.keys()) {
    const Transform X = piano.KeyTransform(k.pitch, 0);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(X.m[i][j], i == j ? 1 : 0, 1e-7) << k.pitch;
    }
    EXPECT_NEAR(X.m[0][3], piano.anchor_x(k.pitch), 1e-7);
    EXPECT_NEAR(X.m[1][3], 0, 1e-7);
    EXPECT_NEAR(X.m[2][3], 0, 1e-7);
  }
}

TEST_F(PianoFixture, PressedKeyFrontEdgeDropsByItsDipAsPressedPointSays) {
  for (const Key& k : keyboard.keys()) {
    const Eigen::Vector3d front_K(k.centre_x, k.top_y, k.front_z);
    const Eigen::Vector3d mid_K(k.centre_x, k.top_y, 0.5 * (k.front_z + k.back_z));
    const Transform rest_inv = piano.KeyTransform(k.pitch, 0).Inverse();
    for (double d : {0.0, 0.25, 0.5, 1.0}) {
      const Transform X = piano.KeyTransform(k.pitch, d);
      for (const auto& p_K : {front_K, mid_K}) {
        const Eigen::Vector3d moved = ToEigen(X.Point(rest_inv.Point(ToVec3(p_K))));
        const Eigen::Vector3d expected = keyboard.PressedPoint(k.pitch, p_K, d);
        EXPECT_LT((moved - expected).norm(), 1e-6) << k.pitch << " at " << d;
      }
    }
    const Eigen::Vector3d down =
        ToEigen(piano.KeyTransform(k.pitch, 1).Point(rest_inv.Point(ToVec3(front_K))));
    EXPECT_NEAR(front_K.y() - down.y(), k.dip_m, 1e-6) << k.pitch;
    // Beyond the travel the key stops; a NaN depression leaves it at rest.
    const Vec3 over = piano.KeyTransform(k.pitch, 3).Point(rest_inv.Point(ToVec3(front_K)));
    EXPECT_NEAR(over.y, down.y(), 1e-7);
    const Vec3 nan = piano.KeyTransform(k.pitch, NAN).Point(rest_inv.Point(ToVec3(front_K)));
    EXPECT_NEAR(nan.y, front_K.y(), 1e-7);
  }
}

TEST_F(PianoFixture, EightyEightInstancesOfAFewPrototypes) {
  EXPECT_EQ(piano.num_instances(), 88);
  // Nine white shapes (C D E F G A B, and the ends A0 and C8) and one black one.
  EXPECT_EQ(piano.num_prototypes(), 10);
  std::set<int> instances;
  for (const Key& k : keyboard.keys())
    instances.insert(piano.instance(k.pitch));
  EXPECT_EQ(instances.size(), 88u);
  // Keys of one pitch class share a prototype away from the ends; black and white never do.
  for (int pitch = 24; pitch + 12 <= 107; ++pitch)
    EXPECT_EQ(&piano.KeyMesh(pitch), &piano.KeyMesh(pitch + 12)) << pitch;
  EXPECT_NE(&piano.KeyMesh(21), &piano.KeyMesh(33));  // A0 has no black key below
  EXPECT_NE(&piano.KeyMesh(108), &piano.KeyMesh(96));
  EXPECT_NE(piano.KeyMesh(60).material, piano.KeyMesh(61).material);
  EXPECT_EQ(&piano.KeyMesh(61), &piano.KeyMesh(63));
}

// Welds vertices at 0.1 µm and counts each directed edge: a closed, consistently oriented
// mesh has every edge once in each direction.
void ExpectClosed(const raytrace::TriangleMesh& mesh, const std::string& what) {
  std::map<std::tuple<long, long, long>, int> ids;
  std::vector<int> weld(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    const auto key =
        std::make_tuple(std::lround(p.x * 1e7), std::lround(p.y * 1e7), std::lround(p.z * 1e7));
    weld[i] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  std::map<std::pair<int, int>, int> edges;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const int a = weld[mesh.indices[t + e]], b = weld[mesh.indices[t + (e + 1) % 3]];
      ASSERT_NE(a, b) << what << ": a degenerate triangle";
      ++edges[{a, b}];
    }
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << what;
    const auto back = edges.find({edge.second, edge.first});
    EXPECT_TRUE(back != edges.end() && back->second == 1) << what << ": an open edge";
  }
}

// The enclosed volume by the divergence theorem (positive for outward-facing triangles).
double Volume(const raytrace::TriangleMesh& mesh) {
  double v = 0;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = ToEigen(mesh.positions[mesh.indices[t]]);
    const Eigen::Vector3d b = ToEigen(mesh.positions[mesh.indices[t + 1]]);
    const Eigen::Vector3d c = ToEigen(mesh.positions[mesh.indices[t + 2]]);
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

TEST_F(PianoFixture, KeyMeshesAreClosedWithTheVolumeOfTheirOutline) {
  for (int pitch : {21, 22, 23, 24, 25, 26, 28, 29, 30, 31, 33, 35, 108}) {
    const Key& k = keyboard.key(pitch);
    const raytrace::TriangleMesh& mesh = piano.KeyMesh(pitch);
    ExpectClosed(mesh, "key " + std::to_string(pitch));
    // Footprint area × height, less what the fillet (and a black key's taper) cuts away.
    const double area = (k.front_x_max - k.front_x_min) * (k.front_z - k.notch_z) +
                        (k.back_x_max - k.back_x_min) * (k.notch_z - k.back_z);
    const double prism = area * (k.top_y - k.bottom_y);
    EXPECT_LT(Volume(mesh), prism) << pitch;
    EXPECT_GT(Volume(mesh), 0.97 * prism) << pitch;
  }
  for (const auto& part : piano.case_meshes())
    ExpectClosed(part, "case part");
}

TEST_F(PianoFixture, KeyMeshesLieInsideTheirOutlinesAndReachTheTop) {
  for (const Key& k : keyboard.keys()) {
    double top = -1;
    for (const Eigen::Vector3d& p : RestVertices(piano, k.pitch)) {
      EXPECT_LE(DistanceToFootprint(k, p.x(), p.z()), 1e-6) << k.pitch;
      EXPECT_GE(p.y(), k.bottom_y - 1e-6);
      EXPECT_LE(p.y(), k.top_y + 1e-6);
      top = std::max(top, p.y());
      // The top face is inset from the outline by at least the fillet's radius.
      if (p.y() > k.top_y - 1e-7) {
        const double r = (k.black ? options.black_bevel_m : options.white_bevel_m) - 1e-6;
        for (const auto& [dx, dz] : {std::pair{r, 0.0}, {-r, 0.0}, {0.0, r}, {0.0, -r}})
          EXPECT_EQ(DistanceToFootprint(k, p.x() + dx, p.z() + dz), 0) << k.pitch;
      }
    }
    EXPECT_NEAR(top, k.top_y, 1e-7) << k.pitch;
  }
}

TEST_F(PianoFixture, NeighbouringKeysKeepTheGapAtRest) {
  const double gap = keyboard.options().gap_m;
  for (int i = 0; i + 1 < solver::kNumKeys; ++i) {
    for (int j = i + 1; j <= std::min(i + 3, solver::kNumKeys - 1); ++j) {
      const Key& a = keyboard.keys()[i];
      const Key& b = keyboard.keys()[j];
      double nearest = 1;
      for (const Eigen::Vector3d& p : RestVertices(piano, a.pitch))
        nearest = std::min(nearest, DistanceToFootprint(b, p.x(), p.z()));
      for (const Eigen::Vector3d& p : RestVertices(piano, b.pitch))
        nearest = std::min(nearest, DistanceToFootprint(a, p.x(), p.z()));
      EXPECT_GE(nearest, gap - 1e-6) << a.pitch << " and " << b.pitch;
    }
  }
}

TEST_F(PianoFixture, CaseStaysClearOfTheKeysTravel) {
  const Key& first = keyboard.keys().front();
  const Key& last = keyboard.keys().back();
  const double top = keyboard.options().black_height_m;
  for (const auto& part : piano.case_meshes()) {
    for (const Vec3& p : part.positions) {
      const bool in_keys = p.x > first.front_x_min && p.x < last.front_x_max &&
                           p.z > first.back_z && p.z < first.front_z &&
                           p.y > first.bottom_y - 0.001 && p.y < top;
      EXPECT_FALSE(in_keys) << p.x << " " << p.y << " " << p.z;
    }
  }
}

TEST(Piano, RaysSeeThePressedKeyWhereTheKeyboardPutsIt) {
  raytrace::Scene scene;
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  Piano piano(keyboard, PianoOptions{}, Transform(), &scene);
  std::array<double, solver::kNumKeys> depression{};
  depression[60 - solver::kLowestPitch] = 1;  // C4 down
  depression[61 - solver::kLowestPitch] = 0.5;
  piano.SetKeyDepressions(depression);
  scene.Commit();
  auto hit_y = [&](double x, double z) {
    const raytrace::Ray ray{Vec3(static_cast<float>(x), 0.5f, static_cast<float>(z)),
                            Vec3(0, -1, 0)};
    const auto hit = scene.Intersect(ray);
    EXPECT_TRUE(hit.has_value());
    return hit ? hit->p.y : 1.0f;
  };
  for (int pitch : {60, 61, 62}) {
    const Key& k = keyboard.key(pitch);
    const Eigen::Vector3d p(k.centre_x, k.top_y, k.black ? k.front_z - 0.02 : k.front_z - 0.01);
    const double d = depression[pitch - solver::kLowestPitch];
    // A vertical ray meets the turned top a hair in front of the turned point: within 0.1 mm.
    EXPECT_NEAR(hit_y(p.x(), p.z()), keyboard.PressedPoint(pitch, p, d).y(), 1e-4) << pitch;
  }
}

TEST(Piano, PlacedInTheWorldByXWK) {
  raytrace::Scene scene;
  const Transform X_WK =
      Transform::Translate({0.3f, 0.7f, -0.2f}) * Transform::Rotate({0, 1, 0}, 0.4f);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  Piano piano(keyboard, PianoOptions{}, X_WK, &scene);
  Piano local(keyboard, PianoOptions{}, Transform(), &scene);
  for (int pitch : {21, 60, 61, 108}) {
    const Vec3 p(0.01f, 0.005f, -0.03f);
    const Vec3 expected = X_WK.Point(local.KeyTransform(pitch, 0.7).Point(p));
    const Vec3 got = piano.KeyTransform(pitch, 0.7).Point(p);
    EXPECT_LT(raytrace::Length(got - expected), 1e-6f) << pitch;
  }
}

TEST(KeyMesh, FilletedBoxIsClosedWithTheRoundedVolume) {
  const raytrace::TriangleMesh box = BuildRoundedBox({0, 0, 0}, {0.1, 0.05, 0.2}, 0.01, 16, 0);
  ExpectClosed(box, "box");
  // Four quarter-round top edges remove (1 − π/4) r² of cross-section along their length; the
  // four mitred corners, counted twice so, give back ∫ inset² dy = (5/3 − π/2) r³ each. The
  // 16-chord polygon cuts ~8e-8 m³ more than the true arc.
  const double r = 0.01;
  const double cut =
      (1 - M_PI / 4) * r * r * 2 * (0.1 + 0.2) - 4 * (5.0 / 3 - M_PI / 2) * r * r * r;
  EXPECT_NEAR(Volume(box), 0.1 * 0.05 * 0.2 - cut, 1.2e-7);
}

// A vertical ray down onto the open lid meets its top where the hinge's turn puts it: at x
// beyond the spine's outside by d, y = top + d tan θ + thickness / cos θ.
TEST(Piano, LidOpensAboutItsHingeOnTheSpine) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  for (double angle : {0.0, 20.0, 35.0}) {
    raytrace::Scene scene;
    PianoOptions options;
    options.lid_angle_deg = angle;
    options.music_desk = false;
    Piano piano(keyboard, options, Transform(), &scene);
    scene.Commit();
    const solver::Key& first = keyboard.keys().front();
    // The case's width starts at x = 0 less the cheek block and its gap (Piano::AddCase).
    const double x_spine = -options.cheek_gap_m - options.cheek_width_m;
    // Behind the lid's front edge, over the spine's half of the case (inside its outline).
    const double z = first.back_z - 0.8, t = std::tan(angle * M_PI / 180);
    for (double d : {0.1, 0.3, 0.5}) {
      const raytrace::Ray ray{Vec3(static_cast<float>(x_spine + d), 3.0f, static_cast<float>(z)),
                              Vec3(0, -1, 0)};
      const auto hit = scene.Intersect(ray);
      ASSERT_TRUE(hit.has_value()) << angle << " " << d;
      const double expected =
          options.case_height_m + d * t + options.lid_thickness_m / std::cos(angle * M_PI / 180);
      EXPECT_NEAR(hit->p.y, expected, 1e-4) << angle << " " << d;
    }
  }
}

// The case, lid and music desk leave the key and fill lights in sight of the hands over the
// keys, and the rim light in sight of the keys from C5 up.
TEST(Piano, CaseLeavesTheSoftboxesInSightOfTheKeys) {
  raytrace::Scene scene;
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  Piano piano(keyboard, PianoOptions{}, Transform(), &scene);
  scene.Commit();
  const StudioOptions studio;
  const Eigen::Vector3d c = KeyboardCentre(keyboard);
  const Vec3 centre(static_cast<float>(c.x()), 0, static_cast<float>(c.z()));
  for (int pitch = 33; pitch <= 100; pitch += 3) {
    const solver::Key& k = keyboard.key(pitch);
    const Vec3 hand(static_cast<float>(k.centre_x), 0.06f, static_cast<float>(k.front_z - 0.04));
    std::vector<const SoftboxOptions*> boxes = {&studio.key, &studio.fill};
    if (pitch >= 72) boxes.push_back(&studio.rim);
    for (const SoftboxOptions* box : boxes) {
      const Vec3 to = centre + box->centre_m - hand;
      const raytrace::Ray ray{hand, raytrace::Normalize(to), raytrace::Length(to)};
      const auto hit = scene.Intersect(ray);
      EXPECT_FALSE(hit.has_value())
          << pitch << " " << box->centre_m.x << " hit at " << (hit ? hit->p.x : 0) << " "
          << (hit ? hit->p.y : 0) << " " << (hit ? hit->p.z : 0);
    }
  }
}

TEST(Piano, RejectsACaseItCannotBuild) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  for (auto bad : {+[](PianoOptions& o) { o.tail_width_m = 2.0; },
                   +[](PianoOptions& o) { o.bentside_start_m = 1.6; },
                   +[](PianoOptions& o) { o.lid_front_m = 1.7; },
                   +[](PianoOptions& o) { o.plate_depth_m = 0.5; }}) {
    raytrace::Scene scene;
    PianoOptions options;
    bad(options);
    EXPECT_THROW(Piano(keyboard, options, Transform(), &scene), Error);
  }
}

// Vertical rays along a line across the case at z (K, m) from x0 to x1: the runs of
// consecutive hits whose y lies in [y_lo, y_hi] (m), each run's centre x.
std::vector<double> RunsAlong(const raytrace::Scene& scene, double z, double x0, double x1,
                              double y_lo, double y_hi) {
  std::vector<double> centres;
  constexpr double kStep = 0.0001;
  double run_start = 0;
  bool in_run = false;
  for (double x = x0; x <= x1; x += kStep) {
    const raytrace::Ray ray{Vec3(static_cast<float>(x), 0.5f, static_cast<float>(z)),
                            Vec3(0, -1, 0)};
    const auto hit = scene.Intersect(ray);
    const bool on = hit.has_value() && hit->p.y >= y_lo && hit->p.y <= y_hi;
    if (on && !in_run) run_start = x;
    if (!on && in_run) centres.push_back(0.5 * (run_start + x - kStep));
    in_run = on;
  }
  return centres;
}

// Strings of the lid-less, desk-less case: seen from above between the pins and the dampers,
// one to three a key (8 single, 20 pairs, 60 triples: 228), their tops string_height_m plus a
// radius above the plate; at the dampers' line a head over each key up to E6 (68), resting
// on the strings.
TEST(Piano, StringsAndDampersOverThePlate) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  PianoOptions options;
  options.lid_angle_deg = 0;
  options.lid_front_m = 1.2;  // the lid folded back behind the dampers
  options.music_desk = false;
  raytrace::Scene scene;
  Piano piano(keyboard, options, Transform(), &scene);
  scene.Commit();
  const double x_spine = -options.cheek_gap_m - options.cheek_width_m;
  const double width = solver::kNumWhiteKeys * keyboard.options().white_pitch_m;
  const double x_end = width + options.cheek_gap_m + options.cheek_width_m;
  const double y_plate = options.case_height_m - options.plate_depth_m;
  const double y_string = y_plate + options.string_height_m;
  // The case's front: behind the fallboard's leaning top (Piano::AddCase).
  const Key& first = keyboard.keys().front();
  const double board_z0 =
      first.back_z - options.felt_gap_m - options.felt_thickness_m - options.name_board_thickness_m;
  const double z_front = board_z0 - options.fallboard_thickness_m -
                         (options.name_board_height_m + options.fallboard_height_m) *
                             std::sin(options.fallboard_tilt_deg * M_PI / 180);
  // Behind the last row of pins (three rows 18 mm apart), in front of the dampers.
  const double z_strings = z_front - options.pin_setback_m - 0.036 - 0.03;
  const std::vector<double> strings = RunsAlong(scene, z_strings, x_spine, x_end, y_string - 1e-4,
                                                y_string + 0.5 * options.wound_diameter_m + 1e-4);
  EXPECT_EQ(strings.size(), 228u);
  for (size_t i = 1; i < strings.size(); ++i)
    EXPECT_GT(strings[i] - strings[i - 1], 0.002) << i;  // apart, bass to treble
  const std::vector<double> dampers =
      RunsAlong(scene, z_front - options.damper_setback_m, x_spine, x_end, y_string + 0.02,
                y_string + 0.5 * options.wound_diameter_m + 0.0201);
  EXPECT_EQ(dampers.size(), 68u);
  // The dampers stop at E6: the last head is centred over key 88's middle string.
  ASSERT_FALSE(dampers.empty());
  ASSERT_EQ(strings.size(), 228u);
  EXPECT_NEAR(dampers.back(), strings[228 - 3 * (108 - 88) - 2], 3e-4);

  // Without strings the case has five meshes fewer and nothing at the strings' height: the
  // five are the ones where the two cases first differ. They stay within the rim's height and
  // above the plate's bottom.
  PianoOptions bare = options;
  bare.strings = false;
  raytrace::Scene bare_scene;
  Piano bare_piano(keyboard, bare, Transform(), &bare_scene);
  bare_scene.Commit();
  const double inside = options.rim_thickness_m + 0.001;
  EXPECT_TRUE(RunsAlong(bare_scene, z_strings, x_spine + inside, x_end - inside, y_string - 1e-4, 1)
                  .empty());
  const auto& with = piano.case_meshes();
  const auto& without = bare_piano.case_meshes();
  ASSERT_EQ(without.size() + 5, with.size());
  size_t k = 0;
  while (k < without.size() && with[k].positions.size() == without[k].positions.size())
    ++k;
  ASSERT_LE(k + 5, with.size());
  size_t triangles = 0;
  for (size_t m = k; m < k + 5; ++m) {
    triangles += with[m].indices.size() / 3;
    for (const Vec3& p : with[m].positions) {
      EXPECT_LT(p.y, options.case_height_m);
      EXPECT_GT(p.y, y_plate - 0.0021);
    }
  }
  // A modest count: a hexagonal rod a string, an octagonal one a pin, boxes for the rest.
  EXPECT_LT(triangles, 15000u);
}

TEST(Piano, RejectsStringsItCannotLayOut) {
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  for (auto bad : {+[](PianoOptions& o) { o.lowest_bichord_pitch = 60; },
                   +[](PianoOptions& o) { o.damper_setback_m = 0.1; },
                   +[](PianoOptions& o) { o.damper_setback_m = 0.29; },
                   +[](PianoOptions& o) { o.string_height_m = 0.06; }}) {
    raytrace::Scene scene;
    PianoOptions options;
    bad(options);
    EXPECT_THROW(Piano(keyboard, options, Transform(), &scene), Error);
    options.strings = false;
    EXPECT_NO_THROW(Piano(keyboard, options, Transform(), &scene));
  }
}

// A rod is a closed hexagonal prism from a to b: its volume is the hexagon's area times the
// length, its ends' centres at a and b.
TEST(KeyMesh, RodIsAClosedPrismBetweenItsEnds) {
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(-0.4, 0.1, 0.05);
  const double r = 0.002;
  const raytrace::TriangleMesh rod = BuildRod(a, b, r, 6, 3);
  EXPECT_EQ(rod.material, 3);
  ExpectClosed(rod, "rod");
  EXPECT_NEAR(Volume(rod), 1.5 * std::sqrt(3.0) * r * r * (b - a).norm(), 1e-10);
  // Every vertex lies r from the axis (or on an end's centre line within it), between the ends.
  const Eigen::Vector3d axis = (b - a).normalized();
  for (const Vec3& p : rod.positions) {
    const Eigen::Vector3d d = ToEigen(p) - a;
    const double t = d.dot(axis);
    EXPECT_GT(t, -1e-6);
    EXPECT_LT(t, (b - a).norm() + 1e-6);
    EXPECT_NEAR((d - t * axis).norm(), r, 1e-6);
  }
  raytrace::TriangleMesh both;
  AppendMesh(rod, &both);
  AppendMesh(rod, &both);
  EXPECT_EQ(both.indices.size(), 2 * rod.indices.size());
  EXPECT_NEAR(Volume(both), 2 * Volume(rod), 1e-12);
  EXPECT_EQ(both.material, 3);
}

}  // namespace
}  // namespace ph::scene
