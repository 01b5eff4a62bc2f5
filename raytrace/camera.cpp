// Camera set-up and ray generation.
#include "raytrace/camera.h"

#include "core/error.h"
#include "raytrace/bsdf.h"

namespace ph::raytrace {

Camera::Camera(const CameraParams& params, int width, int height)
    : params_(params), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw Error("camera: the resolution must be positive");
  if (!(params.fov_y_deg > 0 && params.fov_y_deg < 180)) {
    throw Error("camera: the field of view must lie in (0, 180) degrees");
  }
  const Vec3 view = params.look_at - params.eye;
  if (!(Length(view) > 0)) throw Error("camera: eye and look-at must differ");
  back_ = -Normalize(view);
  const Vec3 r = Cross(params.up, back_);
  if (!(Length(r) > 1e-6f)) throw Error("camera: the up vector is parallel to the view");
  right_ = Normalize(r);
  up_ = Cross(back_, right_);
  if (params.aperture_radius_m < 0 || params.focus_distance_m < 0) {
    throw Error("camera: aperture and focus distance must not be negative");
  }
  tan_half_y_ = std::tan(params.fov_y_deg * kPi / 360);
  aspect_ = static_cast<float>(width) / height;
  focus_ = params.focus_distance_m > 0 ? params.focus_distance_m : Length(view);
  for (int i = 0; i < 3; ++i) {
    X_WC_.m[i][0] = right_[i];
    X_WC_.m[i][1] = up_[i];
    X_WC_.m[i][2] = back_[i];
    X_WC_.m[i][3] = params.eye[i];
  }
}

Ray Camera::GenerateRay(Vec2 film_px, Vec2 lens) const {
  const float sx = (2 * film_px.x / width_ - 1) * tan_half_y_ * aspect_;
  const float sy = (1 - 2 * film_px.y / height_) * tan_half_y_;
  Vec3 d_C = Normalize(Vec3(sx, sy, -1));
  Vec3 o_C(0, 0, 0);
  if (params_.aperture_radius_m > 0) {
    // Thin lens: every ray through the pixel meets the plane of focus at the same point.
    const Vec2 l = SampleUniformDisk(lens);
    const Vec3 focus_point = d_C * (focus_ / -d_C.z);
    o_C = Vec3(params_.aperture_radius_m * l.x, params_.aperture_radius_m * l.y, 0);
    d_C = Normalize(focus_point - o_C);
  }
  return Ray{X_WC_.Point(o_C), Normalize(X_WC_.Vector(d_C)), 1e30f};
}

void Camera::WorldToCamera(float m[16]) const {
  const Transform X_CW = X_WC_.Inverse();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j)
      m[4 * i + j] = X_CW.m[i][j];
  }
  m[12] = m[13] = m[14] = 0;
  m[15] = 1;
}

void Camera::WorldToNdc(float m[16]) const {
  float w2c[16];
  WorldToCamera(w2c);
  // OpenGL-style perspective with near 0.01 m and far 1000 m.
  const float n = 0.01f, f = 1000;
  float p[16] = {};
  p[0] = 1 / (tan_half_y_ * aspect_);
  p[5] = 1 / tan_half_y_;
  p[10] = -(f + n) / (f - n);
  p[11] = -2 * f * n / (f - n);
  p[14] = -1;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k)
        s += p[4 * i + k] * w2c[4 * k + j];
      m[4 * i + j] = s;
    }
  }
}

}  // namespace ph::raytrace
