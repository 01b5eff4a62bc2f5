// Sampling a motion at frame times, and its CSV table.
#include "apps/motion_frames.h"

#include <cstdio>
#include <numbers>
#include <string_view>

namespace ph::apps {

MotionFrame SampleMotionFrame(const solver::Motion& motion, const solver::ArmModel& left,
                              const solver::ArmModel& right, const solver::Keyboard& keyboard,
                              double t_s, solver::ArmData* data) {
  MotionFrame f;
  f.t_s = t_s;
  std::array<Eigen::Vector3d, 2 * solver::kNumFingers> all;
  for (int s = 0; s < 2; ++s) {
    const solver::ArmModel& model = s == 0 ? left : right;
    f.q[s] = motion.Sample(model.side(), t_s);
    solver::ForwardKinematics(model, f.q[s], data);
    for (int i = 0; i < solver::kNumFingers; ++i)
      all[s * solver::kNumFingers + i] = f.pads[s][i] = data->p_KP[i];
  }
  f.keys = solver::KeyDepressions(keyboard, all);
  return f;
}

void WriteMotionFramesCsv(std::ostream& out, const std::vector<MotionFrame>& frames,
                          AngleUnit unit) {
  const bool degrees = unit == AngleUnit::kDegrees;
  const double scale = degrees ? 180.0 / std::numbers::pi : 1.0;
  out << "t_s";
  for (const char* arm : {"left", "right"}) {
    for (std::string_view name : solver::kJointNames)
      out << ',' << arm << '_' << name << (degrees ? "_deg" : "_rad");
    for (int i = 1; i <= solver::kNumFingers; ++i)
      for (const char* axis : {"x", "y", "z"})
        out << ',' << arm << "_f" << i << '_' << axis << "_m";
  }
  for (int p = solver::kLowestPitch; p <= solver::kHighestPitch; ++p)
    out << ",key_" << p;
  out << '\n';
  char buffer[32];
  auto put = [&](double v) {
    std::snprintf(buffer, sizeof buffer, ",%.7g", v);
    out << buffer;
  };
  for (const MotionFrame& f : frames) {
    std::snprintf(buffer, sizeof buffer, "%.6f", f.t_s);
    out << buffer;
    for (int s = 0; s < 2; ++s) {
      for (int j = 0; j < solver::kNumJoints; ++j)
        put(degrees ? f.q[s][j] * scale : f.q[s][j]);
      for (const Eigen::Vector3d& p : f.pads[s])
        for (int a = 0; a < 3; ++a)
          put(p[a]);
    }
    for (double d : f.keys)
      put(d);
    out << '\n';
  }
}

}  // namespace ph::apps
