#include "camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace phase::render {
namespace {

constexpr float kDegree = 3.14159265358979f / 180;

}  // namespace

Vec3f OrbitCamera::eye() const {
  const float az = azimuth * kDegree, el = elevation * kDegree;
  return target +
         distance * Vec3f(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Vec3f e = eye();
  const Vec3f f = (target - e).normalized();
  const Vec3f s = f.cross(Vec3f::UnitY()).normalized();
  const Vec3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  // The near and far planes follow the distance so that depth precision suits any scale.
  const float n = distance * 0.01f, f = distance * 100;
  const float t = 1 / std::tan(fovY * kDegree / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

void OrbitCamera::orbit(float dAzimuth, float dElevation) {
  azimuth = std::fmod(azimuth + dAzimuth, 360.0f);
  elevation = std::clamp(elevation + dElevation, -89.0f, 89.0f);
}

void OrbitCamera::zoom(float factor) {
  distance = std::clamp(distance * factor, 1e-3f, 1e6f);
}

Ray OrbitCamera::ray(float x, float y, int width, int height) const {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float ndcX = 2 * x / static_cast<float>(width) - 1;
  const float ndcY = 1 - 2 * y / static_cast<float>(height);
  const Eigen::Matrix4f inverse = (projection(aspect) * view()).inverse();
  Eigen::Vector4f nearPoint = inverse * Eigen::Vector4f(ndcX, ndcY, -1, 1);
  Eigen::Vector4f farPoint = inverse * Eigen::Vector4f(ndcX, ndcY, 1, 1);
  const Vec3f a = nearPoint.head<3>() / nearPoint.w(), b = farPoint.head<3>() / farPoint.w();
  return {a, (b - a).normalized()};
}

Eigen::Vector3f OrbitCamera::toScreen(const Vec3f& p, int width, int height) const {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const Eigen::Vector4f c = projection(aspect) * view() * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
  if (c.w() <= 0) return {0, 0, 2};
  const Eigen::Vector3f ndc = c.head<3>() / c.w();
  return {(ndc.x() + 1) / 2 * static_cast<float>(width),
          (1 - ndc.y()) / 2 * static_cast<float>(height), ndc.z()};
}

OrbitCamera frameBox(const Vec3f& lo, const Vec3f& hi, float azimuth, float elevation) {
  OrbitCamera camera;
  camera.target = (lo + hi) / 2;
  camera.azimuth = azimuth;
  camera.elevation = elevation;
  // A sphere around the box fits the vertical field of view, with a margin; a point-sized
  // box still gets a sensible distance.
  const float radius = std::max((hi - lo).norm() / 2, 0.5f);
  camera.distance = 0.9f * radius / std::sin(camera.fovY * kDegree / 2);
  return camera;
}

}  // namespace phase::render
