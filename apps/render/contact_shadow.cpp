#include "contact_shadow.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace phase::render {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kSpread = 0.5f;      // blob radius growth per metre of height
constexpr float kFadeHeight = 1.0f;  // m: at this height a shadow is half as dark

/// The mean edge length of the mesh: the spacing of its vertices.
float meanEdge(const Scene& scene) {
  double sum = 0;
  std::size_t count = 0;
  for (const auto& t : scene.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = t[k], b = t[(k + 1) % 3];
      if (a >= scene.points.size() || b >= scene.points.size()) continue;
      sum += (scene.points[a] - scene.points[b]).norm();
      ++count;
    }
  }
  return count ? static_cast<float>(sum / static_cast<double>(count)) : 0;
}

}  // namespace

PlaneFrame::PlaneFrame(const PlaneCollider& plane)
    : center(plane.point), normal(plane.normal.normalized()), half(plane.extent / 2) {
  const Vec3f helper = std::abs(normal.x()) < 0.9f ? Vec3f::UnitX() : Vec3f::UnitZ();
  u = normal.cross(helper).normalized();
  v = normal.cross(u);
}

Eigen::Vector2f PlaneFrame::local(const Vec3f& p) const {
  const Vec3f d = p - center;
  return {d.dot(u) / half, d.dot(v) / half};
}

std::vector<ShadowBlob> shadowBlobs(const Scene& scene, const PlaneCollider& plane) {
  const PlaneFrame frame(plane);
  std::vector<ShadowBlob> blobs;
  // radius: the object's own size; area: what it covers seen from below.
  auto cast = [&](const Vec3f& p, float radius, float area) {
    const float above = (p - frame.center).dot(frame.normal);
    if (above < 0 || radius <= 0) return;
    const float h = std::max(above - radius, 0.0f);
    const float spread = 1.2f * radius + kSpread * h;
    ShadowBlob b;
    b.center = frame.local(p);
    b.radius = spread / frame.half;
    // The kernel (1 - s^2)^2 integrates to pi R^2 / 3 over its disc.
    b.strength = 3 * area / (kPi * spread * spread) / (1 + h / kFadeHeight);
    if (b.strength < 1e-3f || b.center.cwiseAbs().maxCoeff() > 1 + b.radius) return;
    blobs.push_back(b);
  };
  std::vector<std::uint8_t> onMesh(scene.points.size(), 0);
  for (const auto& t : scene.triangles) {
    for (auto i : t)
      if (i < onMesh.size()) onMesh[i] = 1;
  }
  const float edge = meanEdge(scene);
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    if (i < scene.smokeAge.size() && scene.smokeAge[i] >= 0) continue;
    if (onMesh[i] && edge > 0) {
      cast(scene.points[i], std::max(scene.pointRadius, edge / 2), edge * edge);
    } else {
      cast(scene.points[i], scene.pointRadius, kPi * scene.pointRadius * scene.pointRadius);
    }
  }
  for (const auto& s : scene.spheres)
    cast(s.center, s.radius, kPi * s.radius * s.radius);
  return blobs;
}

float occlusionAt(const std::vector<ShadowBlob>& blobs, const Eigen::Vector2f& at) {
  float sum = 0;
  for (const auto& b : blobs) {
    const float s2 = (at - b.center).squaredNorm() / (b.radius * b.radius);
    if (s2 < 1) sum += b.strength * (1 - s2) * (1 - s2);
  }
  return std::min(sum, 1.0f);
}

}  // namespace phase::render
