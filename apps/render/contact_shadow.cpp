#include "contact_shadow.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace phase::render {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kSpread = 0.5f;      // blob radius growth per metre of height
constexpr float kFadeHeight = 1.0f;  // m: at this height a shadow is half as dark

/// Each point's share of the mesh's area: a third of each of its triangles.
std::vector<float> vertexAreas(const Scene& scene) {
  std::vector<float> area(scene.points.size(), 0);
  for (const auto& t : scene.triangles) {
    if (t[0] >= area.size() || t[1] >= area.size() || t[2] >= area.size()) continue;
    const auto& p = scene.points;
    const float a = 0.5f * (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).norm();
    for (auto v : t)
      area[v] += a / 3;
  }
  return area;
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
  const std::vector<float> meshArea = vertexAreas(scene);
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    if (i < scene.smokeAge.size() && scene.smokeAge[i] >= 0) continue;
    if (meshArea[i] > 0) {  // a vertex of a cloth stands for its share of the cloth
      cast(scene.points[i], std::max(scene.pointRadius, std::sqrt(meshArea[i])), meshArea[i]);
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
