#include "frame_data.hpp"

#include <cmath>

#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::cli {
namespace {

constexpr std::uint32_t kNoSurface = UINT32_MAX;

/// Area-weighted vertex normals of every triangle of the frame.
std::vector<std::array<double, 3>> vertexNormals(const FrameData& frame) {
  std::vector<Vec3> sum(frame.positions.size(), Vec3::Zero());
  const auto at = [&](std::uint32_t i) {
    return Eigen::Map<const Vec3>(frame.positions[i].data());
  };
  for (const FrameSurface& s : frame.surfaces) {
    for (const auto& [a, b, c] : s.triangles) {
      // |(b - a) x (c - a)| is twice the triangle's area: larger triangles weigh more.
      const Vec3 n = (at(b) - at(a)).cross(at(c) - at(a));
      sum[a] += n;
      sum[b] += n;
      sum[c] += n;
    }
  }
  std::vector<std::array<double, 3>> normals(sum.size(), {0, 0, 0});
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double length = sum[i].norm();
    if (length > 0) normals[i] = {sum[i].x() / length, sum[i].y() / length, sum[i].z() / length};
  }
  return normals;
}

void addSurfaces(const ParticleSystem& particles, FrameData& frame,
                 std::vector<std::uint32_t>& surfaceOf) {
  const auto& triangles = particles.triangles();
  std::vector<bool> covered(triangles.size(), false);
  std::vector<bool> inTriangle(particles.particleCount(), false);
  for (std::uint32_t k = 0; k < particles.surfaces().size(); ++k) {
    const Surface& s = particles.surfaces()[k];
    FrameSurface& out = frame.surfaces.emplace_back(FrameSurface{s.name, {}});
    for (std::size_t j = s.firstTriangle; j < s.firstTriangle + s.triangleCount; ++j) {
      out.triangles.push_back(triangles[j]);
      covered[j] = true;
    }
    for (std::size_t j = 0; j < s.particles.size(); ++j)
      surfaceOf[s.particles[j]] = k;
  }
  FrameSurface rest{"mesh", {}};
  for (std::size_t j = 0; j < triangles.size(); ++j) {
    if (!covered[j]) rest.triangles.push_back(triangles[j]);
  }
  if (!rest.triangles.empty()) frame.surfaces.push_back(std::move(rest));
  for (const auto& tri : triangles) {
    for (auto v : tri)
      inTriangle[v] = true;
  }
  for (std::uint32_t i = 0; i < particles.particleCount(); ++i) {
    if (!inTriangle[i]) frame.freePoints.push_back(i);
  }
  if (frame.surfaces.empty()) return;
  frame.normals = vertexNormals(frame);
  frame.uvs.assign(particles.particleCount(), {0, 0});
  for (const Surface& s : particles.surfaces()) {
    for (std::size_t j = 0; j < s.particles.size(); ++j)
      frame.uvs[s.particles[j]] = s.uv[j];
  }
}

}  // namespace

std::size_t FrameData::triangleCount() const {
  std::size_t n = 0;
  for (const auto& s : surfaces)
    n += s.triangles.size();
  return n;
}

FrameData frameData(const PhysicalSystem& system, double t, std::span<const double> X) {
  FrameData frame;
  const auto* particles = dynamic_cast<const ParticleSystem*>(&system);
  if (particles == nullptr) {
    std::vector<double> dXdt(X.size());
    system.evaluateDerivatives(X, t, dXdt);
    for (std::size_t i = 0; i + 3 <= X.size(); i += 3) {
      frame.freePoints.push_back(static_cast<std::uint32_t>(frame.positions.size()));
      frame.positions.push_back({X[i], X[i + 1], X[i + 2]});
      frame.velocities.push_back({dXdt[i], dXdt[i + 1], dXdt[i + 2]});
    }
    return frame;
  }
  const std::size_t n = particles->particleCount();
  frame.hasMasses = true;
  const ParticleState state(X, particles->masses());
  bool emitted = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = state.position(i);
    const auto v = state.velocity(i);
    frame.positions.push_back({x.x(), x.y(), x.z()});
    frame.velocities.push_back({v.x(), v.y(), v.z()});
    frame.masses.push_back(particles->mass(i));
    frame.pinned.push_back(particles->pinned(i) ? 1 : 0);
    emitted = emitted || !std::isnan(particles->bornAt(i));
  }
  frame.hasAges = emitted || n == 0;
  if (emitted) {
    for (std::size_t i = 0; i < n; ++i) {
      const double born = particles->bornAt(i);
      frame.ages.push_back(std::isnan(born) ? t : t - born);
    }
  }
  std::vector<std::uint32_t> surfaceOf(n, kNoSurface);
  addSurfaces(*particles, frame, surfaceOf);
  // A spring inside one surface (a cloth's structural, shear and flex springs) is drawn by the
  // surface's triangles; the others (strings, springs between bodies) stay lines.
  for (const auto& force : particles->forces()) {
    if (const auto* springs = dynamic_cast<const Springs*>(force.get())) {
      for (const Spring& s : springs->springs()) {
        if (surfaceOf[s.i] == kNoSurface || surfaceOf[s.i] != surfaceOf[s.j])
          frame.lines.push_back({s.i, s.j});
      }
    }
  }
  return frame;
}

}  // namespace phase::cli
