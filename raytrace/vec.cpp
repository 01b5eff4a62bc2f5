// Transform constructors, products and inverses.
#include "raytrace/vec.h"

#include "core/check.h"

namespace ph::raytrace {

Transform Transform::Translate(const Vec3& t) {
  Transform x;
  x.m[0][3] = t.x;
  x.m[1][3] = t.y;
  x.m[2][3] = t.z;
  return x;
}

Transform Transform::Scale(const Vec3& s) {
  Transform x;
  x.m[0][0] = s.x;
  x.m[1][1] = s.y;
  x.m[2][2] = s.z;
  return x;
}

Transform Transform::Rotate(const Vec3& axis, float angle_rad) {
  const Vec3 a = Normalize(axis);
  const float c = std::cos(angle_rad), s = std::sin(angle_rad), k = 1 - c;
  Transform x;
  x.m[0][0] = a.x * a.x * k + c;
  x.m[0][1] = a.x * a.y * k - a.z * s;
  x.m[0][2] = a.x * a.z * k + a.y * s;
  x.m[1][0] = a.y * a.x * k + a.z * s;
  x.m[1][1] = a.y * a.y * k + c;
  x.m[1][2] = a.y * a.z * k - a.x * s;
  x.m[2][0] = a.z * a.x * k - a.y * s;
  x.m[2][1] = a.z * a.y * k + a.x * s;
  x.m[2][2] = a.z * a.z * k + c;
  return x;
}

float Transform::Determinant() const {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Transform Transform::Inverse() const {
  const float det = Determinant();
  PH_CHECK_MSG(det != 0, "a transform must be invertible");
  const float inv = 1.0f / det;
  Transform r;
  r.m[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * inv;
  r.m[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv;
  r.m[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv;
  r.m[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * inv;
  r.m[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv;
  r.m[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv;
  r.m[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * inv;
  r.m[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv;
  r.m[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv;
  for (int i = 0; i < 3; ++i) {
    r.m[i][3] = -(r.m[i][0] * m[0][3] + r.m[i][1] * m[1][3] + r.m[i][2] * m[2][3]);
  }
  return r;
}

Transform operator*(const Transform& a, const Transform& b) {
  Transform r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j] +
                  (j == 3 ? a.m[i][3] : 0.0f);
    }
  }
  return r;
}

}  // namespace ph::raytrace
