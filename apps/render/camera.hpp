#pragma once
// An orbit camera: it looks at `target` from `distance` away, turned `azimuth` degrees about
// the vertical (y) axis and raised `elevation` degrees above the horizontal.
#include <Eigen/Core>

#include "scene.hpp"

namespace phase::render {

struct Ray {
  Vec3f origin;
  Vec3f direction;  ///< unit length
};

struct OrbitCamera {
  Vec3f target = Vec3f::Zero();
  float azimuth = 0;     ///< degrees; 0 looks along -z
  float elevation = 15;  ///< degrees, kept inside (-89, 89)
  float distance = 5;    ///< > 0
  float fovY = 45;       ///< degrees, vertical field of view

  Vec3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;

  /// Turns by mouse motion (degrees) and zooms by a factor, keeping the limits.
  void orbit(float dAzimuth, float dElevation);
  void zoom(float factor);

  /// The ray through pixel (x, y) of a width x height image, y down from the top.
  Ray ray(float x, float y, int width, int height) const;
  /// Where `p` lands in a width x height image (y down); z > 1 behind the camera.
  Eigen::Vector3f toScreen(const Vec3f& p, int width, int height) const;
};

/// A camera that sees the whole box [lo, hi] from the given angles.
OrbitCamera frameBox(const Vec3f& lo, const Vec3f& hi, float azimuth, float elevation);

}  // namespace phase::render
