#include "frame_data.hpp"

#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::cli {

FrameData frameData(const PhysicalSystem& system, double t, std::span<const double> X) {
  FrameData frame;
  const auto* particles = dynamic_cast<const ParticleSystem*>(&system);
  if (particles == nullptr) {
    std::vector<double> dXdt(X.size());
    system.evaluateDerivatives(X, t, dXdt);
    for (std::size_t i = 0; i + 3 <= X.size(); i += 3) {
      frame.positions.push_back({X[i], X[i + 1], X[i + 2]});
      frame.velocities.push_back({dXdt[i], dXdt[i + 1], dXdt[i + 2]});
    }
    return frame;
  }
  const ParticleState state(X, particles->masses());
  for (std::size_t i = 0; i < particles->particleCount(); ++i) {
    const auto x = state.position(i);
    const auto v = state.velocity(i);
    frame.positions.push_back({x.x(), x.y(), x.z()});
    frame.velocities.push_back({v.x(), v.y(), v.z()});
    frame.masses.push_back(particles->mass(i));
    frame.pinned.push_back(particles->pinned(i) ? 1 : 0);
  }
  for (const auto& force : particles->forces()) {
    if (const auto* springs = dynamic_cast<const Springs*>(force.get())) {
      for (const Spring& s : springs->springs())
        frame.lines.push_back({s.i, s.j});
    }
  }
  return frame;
}

}  // namespace phase::cli
