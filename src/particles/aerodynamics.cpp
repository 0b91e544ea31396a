#include "phase/particles/forces/aerodynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace phase {

Aerodynamics::Aerodynamics(std::vector<Triangle> triangles, const WindField& wind,
                           const Coefficients& c)
    : triangles_(std::move(triangles)), wind_(wind), c_(c) {
  if (!(c.density > 0) || !(c.drag >= 0) || !(c.lift >= 0)) {
    throw std::invalid_argument("aerodynamics: density must be > 0, drag and lift >= 0");
  }
  if (!(wind.gustPeriod > 0) || !(wind.gustWavelength > 0) || !(wind.gustAmplitude >= 0)) {
    throw std::invalid_argument(
        "wind: gust period and wavelength must be > 0, gust amplitude >= 0");
  }
}

void Aerodynamics::accumulate(const ParticleState& state, double t,
                              ForceAccumulator& forces) const {
  for (const Triangle& tri : triangles_) {
    const Vec3 x0 = state.position(tri[0]), x1 = state.position(tri[1]),
               x2 = state.position(tri[2]);
    const Vec3 cross = (x1 - x0).cross(x2 - x0);
    const double twiceArea = cross.norm();
    if (twiceArea == 0) continue;
    const Vec3 centre = (x0 + x1 + x2) / 3;
    const Vec3 air = windEnabled_ ? wind_.at(centre, t) : Vec3::Zero();
    const Vec3 u =
        (state.velocity(tri[0]) + state.velocity(tri[1]) + state.velocity(tri[2])) / 3 - air;
    const double speed = u.norm();
    if (speed == 0) continue;
    const Vec3 direction = u / speed;
    Vec3 n = cross / twiceArea;
    double cosA = n.dot(direction);
    if (cosA < 0) {  // two-sided: use the face the air meets
      n = -n;
      cosA = -cosA;
    }
    const double pressure = 0.5 * c_.density * speed * speed * (0.5 * twiceArea);
    Vec3 force = -pressure * c_.drag * cosA * direction;
    const Vec3 across = n - cosA * direction;  // |across| = sin(a)
    force -= pressure * c_.lift * cosA * across;
    const Vec3 share = force / 3;
    forces.add(tri[0], share);
    forces.add(tri[1], share);
    forces.add(tri[2], share);
  }
}

void Aerodynamics::addJacobian(const ParticleState& state, double t,
                               ForceJacobian& jacobian) const {
  // Drag D = -k (a . u) u, a the area vector turned to the air (a . u >= 0), shared by thirds.
  const double k = 0.5 * c_.density * c_.drag;
  if (k == 0) return;
  const bool exact = jacobian.mode() == ForceJacobianMode::exact;
  for (const Triangle& tri : triangles_) {
    const Vec3 x0 = state.position(tri[0]), x1 = state.position(tri[1]),
               x2 = state.position(tri[2]);
    const Vec3 cross = (x1 - x0).cross(x2 - x0);
    if (cross.squaredNorm() == 0) continue;  // no force (accumulate skips it too)
    const Vec3 centre = (x0 + x1 + x2) / 3;
    const Vec3 air = windEnabled_ ? wind_.at(centre, t) : Vec3::Zero();
    const Vec3 u =
        (state.velocity(tri[0]) + state.velocity(tri[1]) + state.velocity(tri[2])) / 3 - air;
    if (u.squaredNorm() == 0) continue;
    const double side = cross.dot(u) < 0 ? -1.0 : 1.0;
    const Vec3 area = 0.5 * side * cross;
    const double flux = area.dot(u);  // >= 0
    if (!exact) {
      // The symmetric, negative semi-definite part: the 3x3 blocks of (1 1 1)^T (1 1 1) (x) B
      // with B = -k flux I / 9.
      const Mat3 block = (-k * flux / 9) * Mat3::Identity();
      for (auto i : tri) {
        for (auto j : tri)
          jacobian.addVelocity(i, j, block);
      }
      continue;
    }
    // dD/du, and du/dv_j = I/3, du/dx_j = -G/3 (G the wind's gradient at the centre).
    const Mat3 dDdu = -k * (flux * Mat3::Identity() + u * area.transpose());
    const Mat3 viaWind =
        windEnabled_ ? Mat3(-dDdu * wind_.gradient(centre, t) / 3) : Mat3(Mat3::Zero());
    // d(a . u)/dx_j at fixed u: a . u = side/2 (x1 - x0) . ((x2 - x0) x u).
    const Vec3 gradient[3] = {0.5 * side * u.cross(x2 - x1), 0.5 * side * (x2 - x0).cross(u),
                              0.5 * side * u.cross(x1 - x0)};
    const Mat3 velocity = dDdu / 9;
    for (std::size_t j = 0; j < 3; ++j) {
      const Mat3 position = (-k * u * gradient[j].transpose() + viaWind) / 3;
      for (std::size_t i = 0; i < 3; ++i)
        jacobian.add(tri[i], tri[j], position, velocity);
    }
  }
}

void Aerodynamics::addJacobianCouplings(
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) const {
  for (const Triangle& tri : triangles_) {
    pairs.emplace_back(tri[0], tri[1]);
    pairs.emplace_back(tri[1], tri[2]);
    pairs.emplace_back(tri[0], tri[2]);
  }
}

void Aerodynamics::checkIndices(std::size_t particleCount) const {
  for (const Triangle& tri : triangles_) {
    for (auto v : tri) {
      if (v >= particleCount) {
        throw std::invalid_argument("aerodynamics: triangle names particle " + std::to_string(v) +
                                    ", past the last");
      }
    }
  }
}

void Aerodynamics::particlesRemoved(std::span<const std::size_t> newIndex) {
  std::erase_if(triangles_, [&](const Triangle& tri) {
    return newIndex[tri[0]] == kRemoved || newIndex[tri[1]] == kRemoved ||
           newIndex[tri[2]] == kRemoved;
  });
  for (Triangle& tri : triangles_) {
    for (auto& v : tri)
      v = static_cast<std::uint32_t>(newIndex[v]);
  }
}

}  // namespace phase
