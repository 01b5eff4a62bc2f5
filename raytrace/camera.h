// Pinhole and thin-lens cameras: film positions and lens samples to world-space rays.
#pragma once

#include "raytrace/scene.h"

namespace ph::raytrace {

// The camera frame C: origin at the eye, x right, y up, looking along −z (as OpenEXR's
// worldToCamera expects). Positions in metres, W-frame.
struct CameraParams {
  Vec3 eye{0, 0, 1};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_y_deg = 40;  // vertical field of view
  // Thin lens: aperture radius (m; 0 is a pinhole) and focus distance (m; 0 focuses at
  // look_at).
  float aperture_radius_m = 0;
  float focus_distance_m = 0;
};

class Camera {
 public:
  // Validates the parameters (ph::Error); the sensor aspect follows width / height.
  Camera(const CameraParams& params, int width, int height);

  // A ray through film position (x, y) in pixels (0,0 the top-left corner of the image) and
  // lens sample `lens` in [0, 1)².
  Ray GenerateRay(Vec2 film_px, Vec2 lens) const;
  // The image size it was made for, pixels.
  int width() const { return width_; }
  int height() const { return height_; }
  // False for a pinhole, whose rays ignore the lens sample.
  bool UsesLens() const { return params_.aperture_radius_m > 0; }
  // Distance along the view axis −z_C of a world point (m): the depth AOV.
  float ViewDepth(const Vec3& p_W) const { return -Dot(p_W - params_.eye, back_); }

  const Transform& X_WC() const { return X_WC_; }
  // Row-major 4×4 world-to-camera and world-to-NDC (OpenGL clip space) matrices.
  void WorldToCamera(float m[16]) const;
  void WorldToNdc(float m[16]) const;
  const CameraParams& params() const { return params_; }

 private:
  CameraParams params_;
  int width_, height_;
  Vec3 right_, up_, back_;
  float tan_half_y_, aspect_, focus_;
  Transform X_WC_;
};

}  // namespace ph::raytrace
