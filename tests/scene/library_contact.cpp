#include "tests/scene/library_contact.h"

#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/key_frames.h"
#include "tests/test_util.h"

namespace ph::scene::test_library {

std::unique_ptr<Piece> LoadPiece(const std::string& name, double shoulder_offset_m) {
  auto piece = std::make_unique<Piece>();
  piece->performance = scores::ReadPerformance(
      (ph::testing::SourceDir() / "scores/library" / (name + ".musicxml")).string());
  solver::AssignFingering(piece->performance);
  const solver::Keyboard& keyboard = solver::DefaultKeyboard();
  for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    solver::ArmModelOptions options =
        solver::PlacedArmOptions({}, side, piece->performance.notes, keyboard);
    options.placement.centre_x_m += shoulder_offset_m;
    auto model = std::make_unique<solver::ArmModel>(options, side);
    (side == solver::Side::kLeft ? piece->left_model : piece->right_model) = std::move(model);
  }
  solver::MotionOptions options;
  options.key_poses.ik.method = solver::IkMethod::kPrior;
  options.key_poses.hand_clearance = true;
  options.key_poses.finger_shape = true;
  piece->built = std::make_unique<solver::BuiltMotion>(
      solver::BuildMotion(piece->performance, piece->left(), piece->right(), keyboard, options));
  for (int s = 0; s < 2; ++s) {
    const scores::Hand hand = s == 0 ? scores::Hand::kLeft : scores::Hand::kRight;
    for (const solver::KeyFrame& f :
         solver::PlanKeyFrames(piece->performance, hand, keyboard, options.key_frames))
      piece->key_times[s].insert(f.time_s);
    if (!piece->built->frames[s].empty())
      piece->key_times[s].insert(piece->built->frames[s].front().time_s);
  }
  return piece;
}

bool InPlayedWindow(const scores::Note& n, double t) {
  return t >= n.onset_s - 0.15 && t <= n.release_s + 0.1;
}

bool BeingPlayed(const scores::Performance& p, int pitch, double t) {
  for (const scores::Note& n : p.notes) {
    if (n.pitch == pitch && InPlayedWindow(n, t)) return true;
  }
  return false;
}

bool FingerFree(const scores::Performance& p, scores::Hand hand, int finger, double t) {
  for (const scores::Note& n : p.notes) {
    if (n.hand == hand && n.finger == finger && InPlayedWindow(n, t)) return false;
  }
  return true;
}

int DigitOfBone(int bone) {
  if (bone < solver::FingerFirstJoint(1) || bone >= solver::kNumJoints) return 0;
  return bone < solver::FingerFirstJoint(2) ? 1 : 2 + (bone - solver::FingerFirstJoint(2)) / 4;
}

double DepthInUnplayedKey(const raytrace::Vec3& v, const solver::Keyboard& keyboard,
                          const std::array<double, solver::kNumKeys>& depressions,
                          const scores::Performance& p, double t, const solver::Key** key) {
  if (v.y > keyboard.options().black_height_m || v.z > 0.0005 || v.z < -0.16) return 0;
  for (const solver::Key& k : keyboard.keys()) {
    if (v.x < k.front_x_min - 0.001 || v.x > k.front_x_max + 0.001) continue;
    if (!k.ContainsTop(v.x, v.z)) continue;
    const double top = k.top_y - depressions[k.pitch - solver::kLowestPitch] * k.dip_m;
    if (v.y < top - 0.0005 && v.y > k.bottom_y && !BeingPlayed(p, k.pitch, t)) {
      *key = &k;
      return top - v.y;
    }
  }
  return 0;
}

}  // namespace ph::scene::test_library
