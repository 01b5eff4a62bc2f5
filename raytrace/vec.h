// Small float vector, colour and frame types shared by the whole renderer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ph::raytrace {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;

// A 3-vector of floats: a point or direction (metres in the frame named by its variable) or an
// RGB triple (linear Rec.709 radiance, W/(m²·sr) per channel, or a reflectance in [0, 1]).
struct Vec3 {
  float x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(float x_in, float y_in, float z_in) : x(x_in), y(y_in), z(z_in) {}
  constexpr explicit Vec3(float v) : x(v), y(v), z(v) {}

  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  Vec3& operator*=(const Vec3& o) {
    x *= o.x;
    y *= o.y;
    z *= o.z;
    return *this;
  }
  Vec3& operator*=(float s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  Vec3& operator/=(float s) { return *this *= 1.0f / s; }
};

using Color = Vec3;

struct Vec2 {
  float x = 0, y = 0;
};

inline Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
inline Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
inline Vec3 operator*(Vec3 a, const Vec3& b) {
  return a *= b;
}
inline Vec3 operator*(Vec3 a, float s) {
  return a *= s;
}
inline Vec3 operator*(float s, Vec3 a) {
  return a *= s;
}
inline Vec3 operator/(Vec3 a, float s) {
  return a /= s;
}
inline Vec3 operator/(const Vec3& a, const Vec3& b) {
  return {a.x / b.x, a.y / b.y, a.z / b.z};
}

inline float Dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline float AbsDot(const Vec3& a, const Vec3& b) {
  return std::abs(Dot(a, b));
}
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float LengthSquared(const Vec3& a) {
  return Dot(a, a);
}
inline float Length(const Vec3& a) {
  return std::sqrt(Dot(a, a));
}
inline Vec3 Normalize(const Vec3& a) {
  return a / Length(a);
}
inline Vec3 Min(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 Max(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline float MaxComponent(const Vec3& a) {
  return std::max(a.x, std::max(a.y, a.z));
}
inline float MinComponent(const Vec3& a) {
  return std::min(a.x, std::min(a.y, a.z));
}
inline Vec3 Abs(const Vec3& a) {
  return {std::abs(a.x), std::abs(a.y), std::abs(a.z)};
}
inline bool IsBlack(const Color& c) {
  return c.x == 0 && c.y == 0 && c.z == 0;
}
inline bool IsFinite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
// Rec.709 luminance of a linear RGB colour.
inline float Luminance(const Color& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}
inline Vec3 Lerp(float t, const Vec3& a, const Vec3& b) {
  return (1 - t) * a + t * b;
}
inline Vec3 FaceForward(const Vec3& n, const Vec3& v) {
  return Dot(n, v) < 0 ? -n : n;
}

// An orthonormal frame; the z axis is the normal. Local directions of BSDFs live in it.
struct Frame {
  Vec3 s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};

  // Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017), Listing 3.
  static Frame FromZ(const Vec3& n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    Frame f;
    f.s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    f.t = {b, sign + n.y * n.y * a, -n.y};
    f.n = n;
    return f;
  }
  Vec3 ToLocal(const Vec3& v) const { return {Dot(v, s), Dot(v, t), Dot(v, n)}; }
  Vec3 ToWorld(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

// An affine transform X_AB taking points of frame B into frame A: p_A = R p_B + t, stored
// row-major as a 3×4 matrix [R | t] (R unitless, t in metres).
struct Transform {
  float m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};

  static Transform Translate(const Vec3& t);
  static Transform Scale(const Vec3& s);
  // Rotation by `angle_rad` about the unit `axis` (right-handed).
  static Transform Rotate(const Vec3& axis, float angle_rad);

  Vec3 Point(const Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  Vec3 Vector(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  // Applies the transpose of the 3×3 part: with the inverse transform this maps normals.
  Vec3 TransposedVector(const Vec3& v) const {
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
  }
  Transform Inverse() const;
  float Determinant() const;
};

Transform operator*(const Transform& a, const Transform& b);

}  // namespace ph::raytrace
