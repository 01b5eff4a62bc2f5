// Unit dual quaternions in float for skinning: conversion from a rigid transform, weighted
// blending and the transform of points and directions (Kavan et al. 2008, "Geometric Skinning
// with Approximate Dual Quaternion Blending", ACM TOG 27(4)).
#pragma once

#include <Eigen/Geometry>

#include "raytrace/vec.h"

namespace ph::scene {

// q = q0 + ε qe: q0 = (w, x, y, z) the rotation, qe = ½ (0, t) q0 the translation t (m).
// Blends of unit dual quaternions are not unit; the transforms below normalise by |q0|².
struct DualQuaternion {
  float w = 1, x = 0, y = 0, z = 0;
  float dw = 0, dx = 0, dy = 0, dz = 0;

  // The dual quaternion of a rigid transform X (rotation R, translation t in m). Eigen's
  // quaternion from R is unit to double precision before it is rounded to float.
  static DualQuaternion FromIsometry(const Eigen::Isometry3d& X) {
    Eigen::Quaterniond r(X.linear());
    r.normalize();
    const Eigen::Vector3d t = X.translation();
    DualQuaternion q;
    q.w = static_cast<float>(r.w());
    q.x = static_cast<float>(r.x());
    q.y = static_cast<float>(r.y());
    q.z = static_cast<float>(r.z());
    // qe = ½ (0, t) q0 (quaternion product).
    q.dw = static_cast<float>(-0.5 * (t.x() * r.x() + t.y() * r.y() + t.z() * r.z()));
    q.dx = static_cast<float>(0.5 * (t.x() * r.w() + t.y() * r.z() - t.z() * r.y()));
    q.dy = static_cast<float>(0.5 * (-t.x() * r.z() + t.y() * r.w() + t.z() * r.x()));
    q.dz = static_cast<float>(0.5 * (t.x() * r.y() - t.y() * r.x() + t.z() * r.w()));
    return q;
  }

  // Dot product of the rotation parts: negative when the two are on opposite hemispheres
  // (the antipodality of Kavan et al. §4: q and −q are the same rotation).
  float RotationDot(const DualQuaternion& o) const { return w * o.w + x * o.x + y * o.y + z * o.z; }

  // this += s · o, the blend of Eq. (4) (DLB) before normalisation.
  void AddScaled(float s, const DualQuaternion& o) {
    w += s * o.w;
    x += s * o.x;
    y += s * o.y;
    z += s * o.z;
    dw += s * o.dw;
    dx += s * o.dx;
    dy += s * o.dy;
    dz += s * o.dz;
  }
};

// The normalised blend applied to a point and a direction: p' = R p + t and n' = R n, with
// R and t of q / |q0| (Kavan et al. 2008, Eq. (4) and §3). Written so that a blend whose
// vector parts are all exactly zero returns p and n unchanged, bit for bit.
inline void TransformByBlend(const DualQuaternion& q, const raytrace::Vec3& p,
                             const raytrace::Vec3& n, raytrace::Vec3* p_out,
                             raytrace::Vec3* n_out) {
  const float inv = 1.0f / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const raytrace::Vec3 v(q.x, q.y, q.z);
  const raytrace::Vec3 ve(q.dx, q.dy, q.dz);
  // Rotation by an unnormalised quaternion: p + 2 v × (v × p + w p) / |q|².
  const raytrace::Vec3 rp = raytrace::Cross(v, raytrace::Cross(v, p) + q.w * p);
  const raytrace::Vec3 rn = raytrace::Cross(v, raytrace::Cross(v, n) + q.w * n);
  // Translation: the vector part of 2 qe q0* / |q0|² = 2 (w ve − dw v + v × ve) / |q0|².
  const raytrace::Vec3 t = q.w * ve - q.dw * v + raytrace::Cross(v, ve);
  const float two_inv = 2.0f * inv;
  *p_out = p + two_inv * (rp + t);
  *n_out = n + two_inv * rn;
}

}  // namespace ph::scene
