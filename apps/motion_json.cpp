// Writes and reads the motion file's config, notes, key poses and metrics.
#include "apps/motion_json.h"

#include <fstream>
#include <utility>

#include "config/arm_model_config.h"
#include "core/error.h"
#include "solver/fingering.h"

namespace ph::apps {

using nlohmann::json;

solver::IkMethod MethodFromLetter(const std::string& letter) {
  if (letter == "A") return solver::IkMethod::kSimple;
  if (letter == "B") return solver::IkMethod::kWeighted;
  if (letter == "C") return solver::IkMethod::kPrior;
  if (letter == "D") return solver::IkMethod::kWeightedPrior;
  throw Error("unknown IK method '" + letter + "'; use A, B, C or D");
}

solver::MotionOptions ToMotionOptions(const MotionConfig& config) {
  solver::MotionOptions o;
  o.key_poses.ik.method = MethodFromLetter(config.method);
  if (config.keyframes != "a" && config.keyframes != "b")
    throw Error("unknown key-frame group '" + config.keyframes + "'; use a or b");
  o.key_frames.pre_keying = config.keyframes == "b";
  o.interpolation = solver::ParseInterpolation(config.interp);
  o.key_poses.hand_clearance = config.clearance;
  o.key_poses.finger_shape = config.clearance;
  return o;
}

solver::ArmModelOptions ToArmModelOptions(const MotionConfig& config) {
  solver::ArmModelOptions arm;
  if (!config.hand_config.empty()) arm = config::LoadArmModelOptions(config.hand_config);
  if (config.prior_covariance == "identity") {
    arm.prior_covariance = solver::PriorCovariance::kIdentity;
  } else if (config.prior_covariance == "anatomical") {
    arm.prior_covariance = solver::PriorCovariance::kAnatomical;
  } else if (!config.prior_covariance.empty()) {
    throw Error("unknown prior covariance '" + config.prior_covariance +
                "'; use anatomical or identity");
  }
  return arm;
}

namespace {

// The score with every note fingered: its own fingers (none under ignore_given), the rest chosen.
scores::Performance Fingered(scores::Performance p, bool ignore_given) {
  if (ignore_given)
    for (scores::Note& n : p.notes)
      n.finger.reset();
  solver::AssignFingering(p);
  return p;
}

}  // namespace

ScoreMotion::ScoreMotion(scores::Performance score, const MotionConfig& config)
    : performance(Fingered(std::move(score), config.ignore_given)),
      hand(ToArmModelOptions(config)),
      left(solver::PlacedArmOptions(hand, solver::Side::kLeft, performance.notes,
                                    solver::DefaultKeyboard()),
           solver::Side::kLeft),
      right(solver::PlacedArmOptions(hand, solver::Side::kRight, performance.notes,
                                     solver::DefaultKeyboard()),
            solver::Side::kRight),
      built(solver::BuildMotion(performance, left, right, solver::DefaultKeyboard(),
                                ToMotionOptions(config))) {}

json ConfigJson(const MotionConfig& c, const solver::MotionOptions& o) {
  const solver::KeyFrameOptions& k = o.key_frames;
  const solver::IkOptions& ik = o.key_poses.ik;
  return {{"score", c.score},
          {"method", c.method},
          {"ik_method", solver::ToString(ik.method)},
          {"keyframes", c.keyframes},
          {"interp", c.interp},
          {"fps", c.fps},
          {"hand_config", c.hand_config},
          {"ignore_given", c.ignore_given},
          {"clearance", c.clearance},
          {"key_frames",
           {{"pre_keying", k.pre_keying},
            {"pre_keying_s", k.pre_keying_s},
            {"over_m", k.over_m},
            {"release_lift_s", k.release_lift_s},
            {"merge_s", k.merge_s},
            {"min_pre_keying_s", k.min_pre_keying_s}}},
          {"key_poses",
           {{"clearance_m", o.key_poses.clearance_m},
            {"max_clearance_passes", o.key_poses.max_clearance_passes}}},
          {"ik",
           {{"tolerance_m", ik.tolerance_m},
            {"max_iterations", ik.max_iterations},
            {"step_tolerance_rad", ik.step_tolerance_rad},
            {"damping", ik.damping},
            {"damping_length_m", ik.damping_length_m},
            {"max_step_rad", ik.max_step_rad},
            {"stall_iterations", ik.stall_iterations}}}};
}

json NotesJson(const std::vector<scores::Note>& notes) {
  json out = json::array();
  for (const scores::Note& n : notes)
    out.push_back({{"pitch", n.pitch},
                   {"onset_s", n.onset_s},
                   {"release_s", n.release_s},
                   {"hand", scores::ToString(n.hand)},
                   {"finger", n.finger.value_or(0)}});
  return out;
}

json KeyPosesJson(const solver::Motion& motion) {
  json out;
  for (solver::Side side : {solver::Side::kLeft, solver::Side::kRight}) {
    const solver::ArmTrack& t = motion.track(side);
    json arm = json::array();
    for (std::size_t i = 0; i < t.time_s.size(); ++i)
      arm.push_back({{"time_s", t.time_s[i]},
                     {"q", std::vector<double>(t.q[i].data(), t.q[i].data() + solver::kNumJoints)},
                     {"residual_m", t.residual_m[i]},
                     {"converged", t.status[i] == solver::IkStatus::kConverged}});
    out[side == solver::Side::kLeft ? "left" : "right"] = std::move(arm);
  }
  return out;
}

json MetricsJson(const solver::MotionMetrics& m) {
  // Only the joints that were on a limit at all, as frame counts.
  json on_limit = json::array();
  for (int s = 0; s < 2; ++s) {
    for (int j = 0; j < solver::kNumJoints; ++j) {
      const solver::MotionMetrics::OnLimit& c = m.on_limit[s][j];
      if (c.lower == 0 && c.upper == 0) continue;
      on_limit.push_back({{"arm", s == 0 ? "left" : "right"},
                          {"joint", solver::kJointNames[j]},
                          {"lower_frames", c.lower},
                          {"upper_frames", c.upper}});
    }
  }
  return {{"frames", m.frames},
          {"precision", m.precision},
          {"recall", m.recall},
          {"f1", m.f1},
          {"true_positives", m.true_positives},
          {"false_positives", m.false_positives},
          {"false_negatives", m.false_negatives},
          {"notes_timed", m.onset_errors.size()},
          {"missed_notes", m.missed_notes},
          {"mean_abs_onset_error_s", m.mean_abs_onset_error_s},
          {"max_abs_onset_error_s", m.max_abs_onset_error_s},
          {"false_presses", m.false_presses},
          {"max_false_depression", m.max_false_depression},
          {"limit_violations", m.limit_violations},
          {"on_limit", on_limit},
          {"mean_prior_energy", m.mean_prior_energy},
          {"max_prior_energy", m.max_prior_energy},
          {"peak_fingertip_speed_mps", m.peak_fingertip_speed_mps},
          {"mean_squared_jerk", m.mean_squared_jerk},
          {"peak_arm_speed_rad_s", m.peak_arm_speed_rad_s},
          {"arm_snaps", m.arm_snaps},
          {"peak_arm_side", m.peak_arm_side == solver::Side::kLeft ? "left" : "right"},
          {"peak_arm_joint",
           m.peak_arm_joint < 0 ? json(nullptr) : json(solver::kJointNames[m.peak_arm_joint])},
          {"peak_arm_time_s", m.peak_arm_time_s},
          {"finger_flips", m.finger_flips},
          {"key_poses", m.key_poses},
          {"unreachable_poses", m.unreachable_poses},
          {"mean_ik_residual_m", m.mean_ik_residual_m},
          {"max_ik_residual_m", m.max_ik_residual_m}};
}

namespace {

solver::ArmTrack TrackFromJson(const json& arm) {
  solver::ArmTrack t;
  for (const json& pose : arm) {
    const std::vector<double> q = pose.at("q").get<std::vector<double>>();
    if (q.size() != solver::kNumJoints) throw Error("a key pose needs 27 joint angles");
    t.time_s.push_back(pose.at("time_s").get<double>());
    if (t.time_s.size() > 1 && !(t.time_s.back() > t.time_s[t.time_s.size() - 2]))
      throw Error("key poses must be in increasing time");
    t.q.push_back(Eigen::Map<const solver::JointVector>(q.data()));
    t.residual_m.push_back(pose.at("residual_m").get<double>());
    t.status.push_back(pose.at("converged").get<bool>() ? solver::IkStatus::kConverged
                                                        : solver::IkStatus::kUnreachable);
  }
  if (t.time_s.empty()) throw Error("an arm has no key poses");
  return t;
}

}  // namespace

LoadedMotion ReadMotionFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the motion file");
  LoadedMotion out;
  try {
    const json j = json::parse(in);
    const json& c = j.at("config");
    out.config.score = c.at("score").get<std::string>();
    out.config.method = c.at("method").get<std::string>();
    out.config.keyframes = c.at("keyframes").get<std::string>();
    out.config.interp = c.at("interp").get<std::string>();
    out.config.fps = c.at("fps").get<double>();
    out.config.hand_config = c.at("hand_config").get<std::string>();
    // Files written before the option were made without it.
    out.config.clearance = c.contains("clearance") && c.at("clearance").get<bool>();
    // Written by `compare --sigma`; `motion` uses the hand file's.
    if (c.contains("prior_covariance"))
      out.config.prior_covariance = c.at("prior_covariance").get<std::string>();
    for (const json& n : j.at("notes")) {
      scores::Note note;
      note.pitch = n.at("pitch").get<int>();
      note.onset_s = n.at("onset_s").get<double>();
      note.release_s = n.at("release_s").get<double>();
      note.hand =
          n.at("hand").get<std::string>() == "left" ? scores::Hand::kLeft : scores::Hand::kRight;
      if (n.at("finger").get<int>() > 0) note.finger = n.at("finger").get<int>();
      out.notes.push_back(note);
    }
    for (const json& w : j.at("warnings"))
      out.warnings.push_back(w.get<std::string>());
    const json& poses = j.at("key_poses");
    out.motion = std::make_unique<solver::Motion>(TrackFromJson(poses.at("left")),
                                                  TrackFromJson(poses.at("right")),
                                                  solver::ParseInterpolation(out.config.interp));
  } catch (const json::exception& e) {
    throw Error(path + ": not a pianohands motion file: " + e.what());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  if (!(out.config.fps > 0 && out.config.fps <= 10000))
    throw Error(path + ": fps must be in (0, 10000]");
  return out;
}

}  // namespace ph::apps
