// The 88-key layout of keyboard.h: geometry from KeyboardOptions, strike points and key rotation.
#include "solver/keyboard.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/check.h"

namespace ph::solver {
namespace {

// Black-key centres from the left edge of their octave's C, in white-key pitches (anatomy.md
// §2.3: equal slots at the back, 3W/5 for C..E and 4W/7 for F..B); -1 for white pitch classes.
constexpr std::array<double, 12> kBlackOffsetW = {-1,         0.9, -1,  2.1, -1,         -1,
                                                  27.0 / 7.0, -1,  5.0, -1,  43.0 / 7.0, -1};

// Strike depths behind the front end of the key (anatomy.md §2.3's IK contact points).
constexpr double kBlackStrikeLong = 0.015;   // fingers 2–4
constexpr double kBlackStrikeShort = 0.010;  // thumb and little finger
constexpr double kWhiteStrikeLong = 0.030;   // fingers 2–4, hand in front of the black keys
constexpr double kWhiteStrikeFive = 0.025;
constexpr double kWhiteStrikeThumb = 0.020;
constexpr double kWhiteStrikeThumbIn = 0.045;  // thumb while the hand is among the black keys
constexpr double kWhiteStrikeBackIn = 0.012;   // behind the black keys' front ends
// The thumb and the little finger of a chord spanning an octave (StrikeContext::chord_pitches).
// Spread over an octave, the short thumb lies 60–75 mm behind the little finger's pad along the
// hand, so with both struck about as deep the hand yawed 20° toward the little finger: the wrist
// at its ulnar limit, the elbow drawn in across the body (shoulder abduction −15°), and with it
// the palm rolled 50° toward the little finger although the forearm's pronation was at its limit.
// The flexed fingers then leant into the keys beside their own (the chords' right middle DIP
// 9 mm inside A4 through C-E-G-C). With the thumb at the front edge and the little finger as deep
// as the long fingers the hand stays nearly square to the keys (yaw 21.5° -> 5.9°, at 1.0 s of
// the chords). Over five shoulder offsets (scene_contact_noise) the chords' frames with skin in
// unplayed keys went 362 -> 114.8 (68-190). Measured with a rule over the neighbours in time and
// the thumb's outer distal capsules shortened: the thumb 10 mm in gave 323, the thumb 20 mm in
// with the little finger 30 mm 365, the thumb 5 mm in with the little finger 25 mm 349.
constexpr double kWhiteStrikeThumbOctave = 0.005;
constexpr double kWhiteStrikeFiveOctave = 0.030;
// A finger too wide for a white key's back part strikes this far in front of the black keys'
// front ends: the fingertip reaches 5–7 mm past the pad, and the pressed key tilts it back.
constexpr double kWhiteStrikeBeforeBlack = 0.010;
// A black key this close (semitones) in the same hand's context draws the hand in.
constexpr int kBlackNearSemitones = 7;

int PitchClass(int pitch) {
  return ((pitch % 12) + 12) % 12;
}

// The left edge of the slot of the C at or below `pitch`, in white-key pitches from A0's left
// edge: C1 (MIDI 24) is white key 2, and each octave adds 7.
int OctaveCWhiteIndex(int pitch) {
  return 7 * (pitch / 12 - 1) - 5;
}

bool BlackNear(int pitch, std::span<const int> neighbours) {
  return std::any_of(neighbours.begin(), neighbours.end(), [pitch](int n) {
    return n != pitch && IsBlackPitch(n) && std::abs(n - pitch) <= kBlackNearSemitones;
  });
}

// Semitones from the lowest to the highest of `pitch` and `others`.
int Span(int pitch, std::span<const int> others) {
  int lowest = pitch, highest = pitch;
  for (const int p : others) {
    lowest = std::min(lowest, p);
    highest = std::max(highest, p);
  }
  return highest - lowest;
}

}  // namespace

bool IsBlackPitch(int pitch) {
  return kBlackOffsetW[PitchClass(pitch)] >= 0;
}

std::vector<Eigen::Vector2d> Key::Outline() const {
  std::vector<Eigen::Vector2d> corners;
  corners.emplace_back(front_x_min, front_z);
  corners.emplace_back(front_x_max, front_z);
  if (back_x_max < front_x_max) {
    corners.emplace_back(front_x_max, notch_z);
    corners.emplace_back(back_x_max, notch_z);
  }
  corners.emplace_back(back_x_max, back_z);
  corners.emplace_back(back_x_min, back_z);
  if (back_x_min > front_x_min) {
    corners.emplace_back(back_x_min, notch_z);
    corners.emplace_back(front_x_min, notch_z);
  }
  return corners;
}

bool Key::ContainsTop(double x, double z) const {
  if (black) return std::abs(x - centre_x) <= 0.5 * top_width && z >= back_z && z <= front_z;
  const bool in_front = x >= front_x_min && x <= front_x_max && z >= notch_z && z <= front_z;
  const bool in_back = x >= back_x_min && x <= back_x_max && z >= back_z && z <= notch_z;
  return in_front || in_back;
}

Keyboard::Keyboard(const KeyboardOptions& options) : options_(options) {
  const KeyboardOptions& o = options_;
  PH_CHECK(o.white_pitch_m > o.gap_m && o.gap_m >= 0);
  PH_CHECK(o.black_length_m < o.white_length_m && o.black_width_m >= o.black_top_width_m);
  PH_CHECK(o.white_dip_m > 0 && o.black_dip_m > 0);
  const double w = o.white_pitch_m;
  const double half_gap = 0.5 * o.gap_m;
  const double black_front_z = -(o.white_length_m - o.black_length_m);
  const double back_z = -o.white_length_m;
  auto black_centre = [&](int pitch) {
    return w * (OctaveCWhiteIndex(pitch) + kBlackOffsetW[PitchClass(pitch)]);
  };

  // White keys first: their slots fix the black keys' neighbours.
  int white_index = 0;
  for (int pitch = kLowestPitch; pitch <= kHighestPitch; ++pitch) {
    Key& k = keys_[pitch - kLowestPitch];
    k.pitch = pitch;
    k.black = IsBlackPitch(pitch);
    k.back_z = back_z;
    k.bottom_y = -o.white_height_m;
    if (k.black) {
      k.centre_x = black_centre(pitch);
      k.front_x_min = k.back_x_min = k.centre_x - 0.5 * o.black_width_m;
      k.front_x_max = k.back_x_max = k.centre_x + 0.5 * o.black_width_m;
      k.front_z = k.notch_z = black_front_z;
      k.top_y = o.black_height_m;
      k.top_width = o.black_top_width_m;
      k.dip_m = o.black_dip_m;
    } else {
      k.white_index = white_index++;
      k.front_x_min = w * k.white_index + half_gap;
      k.front_x_max = w * (k.white_index + 1) - half_gap;
      k.centre_x = 0.5 * (k.front_x_min + k.front_x_max);
      // The back part stops a gap short of each black neighbour that exists on the keyboard.
      k.back_x_min = k.front_x_min;
      k.back_x_max = k.front_x_max;
      if (HasKey(pitch - 1) && IsBlackPitch(pitch - 1))
        k.back_x_min = black_centre(pitch - 1) + 0.5 * o.black_width_m + o.gap_m;
      if (HasKey(pitch + 1) && IsBlackPitch(pitch + 1))
        k.back_x_max = black_centre(pitch + 1) - 0.5 * o.black_width_m - o.gap_m;
      k.front_z = 0;
      k.notch_z = black_front_z + o.gap_m;
      k.top_y = 0;
      k.top_width = k.front_x_max - k.front_x_min;
      k.dip_m = o.white_dip_m;
    }
    k.pivot_K = Eigen::Vector3d(k.centre_x, k.top_y, k.back_z);
    k.max_angle_rad = std::asin(k.dip_m / (k.front_z - k.back_z));
  }
  PH_CHECK(white_index == kNumWhiteKeys);
}

const Key& Keyboard::key(int pitch) const {
  PH_CHECK_MSG(HasKey(pitch), "a MIDI pitch of the 88 keys, 21..108");
  return keys_[pitch - kLowestPitch];
}

Eigen::Vector3d Keyboard::StrikePoint(int pitch, const StrikeContext& context) const {
  const Key& k = key(pitch);
  const int finger = context.finger;
  PH_CHECK(finger >= 1 && finger <= 5);
  if (k.black) {
    const bool short_finger = finger == 1 || finger == 5;
    const double depth = short_finger ? kBlackStrikeShort : kBlackStrikeLong;
    return {k.centre_x, k.top_y, k.front_z - depth};
  }
  const bool in_among_black = BlackNear(pitch, context.neighbour_pitches);
  // The black keys' front ends lie one gap behind the notch.
  const double black_front_z = k.notch_z - options_.gap_m;
  if (in_among_black && finger != 1) {
    // The narrow back part (C8 has none narrower: its back part is its full width), when the
    // finger fits between the black keys there with a gap to each side (a finger pressed 10 mm
    // down between them would otherwise take both black neighbours down with its sides), and
    // when the hand is not stretched across an octave (an extended finger lies over them). The
    // neighbours are not empty here: one of them is the black key near.
    const bool stretched = Span(pitch, context.neighbour_pitches) >= options_.stretch_semitones;
    if (!stretched && k.back_x_max - k.back_x_min >= options_.finger_width_m + 2 * options_.gap_m) {
      const double x = 0.5 * (k.back_x_min + k.back_x_max);
      return {x, k.top_y, black_front_z - kWhiteStrikeBackIn};
    }
    // Otherwise on the full-width front part, centred, just in front of the black keys.
    return {k.centre_x, k.top_y,
            std::min(k.front_z - kWhiteStrikeLong, black_front_z + kWhiteStrikeBeforeBlack)};
  }
  // Three notes or more: a two-note octave leaves the fingers between free to rise, and moving
  // its thumb and little finger put the next pose of the corpus sonata facile's left arm (after
  // its G2-G3 octaves, D4-A4-C5 at the arm's reach, method C b) 0.5 mm out of reach.
  const bool octave = context.chord_pitches.size() >= 2 &&
                      Span(pitch, context.chord_pitches) >= options_.stretch_semitones;
  double depth = kWhiteStrikeLong;
  if (finger == 1) {
    depth = in_among_black ? kWhiteStrikeThumbIn
                           : (octave ? kWhiteStrikeThumbOctave : kWhiteStrikeThumb);
  }
  if (finger == 5) depth = octave ? kWhiteStrikeFiveOctave : kWhiteStrikeFive;
  return {k.centre_x, k.top_y, k.front_z - depth};
}

Eigen::Vector3d Keyboard::PressedPoint(int pitch, const Eigen::Vector3d& p_K,
                                       double fraction) const {
  const Key& k = key(pitch);
  const double angle = std::clamp(fraction, 0.0, 1.0) * k.max_angle_rad;
  // Rotate (y, z) about the hinge line (along +x) so that the front goes down.
  const double dy = p_K.y() - k.pivot_K.y();
  const double dz = p_K.z() - k.pivot_K.z();
  const double c = std::cos(angle), s = std::sin(angle);
  return {p_K.x(), k.pivot_K.y() + dy * c - dz * s, k.pivot_K.z() + dy * s + dz * c};
}

const Keyboard& DefaultKeyboard() {
  static const Keyboard keyboard;
  return keyboard;
}

}  // namespace ph::solver
