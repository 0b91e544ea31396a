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
