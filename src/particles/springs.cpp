#include "phase/particles/forces/springs.hpp"

#include <stdexcept>
#include <string>

#include "phase/ode/threads.hpp"
#include "spring_law.hpp"

namespace phase {

void Springs::add(const Spring& spring) {
  if (spring.i == spring.j) {
    throw std::invalid_argument("spring: both ends are particle " + std::to_string(spring.i));
  }
  detail::checkSpringConstants(spring.stiffness, spring.damping, spring.restLength, "spring");
  springs_.push_back(spring);
  incidenceValid_ = false;
}

namespace {

// Springs (and particles) per chunk: below twice this the serial loop runs.
constexpr std::size_t kGrain = 2048;

Vec3 forceOf(const Spring& s, const ParticleState& state) {
  return detail::springForce(state.position(s.i) - state.position(s.j),
                             state.velocity(s.i) - state.velocity(s.j), s.stiffness, s.damping,
                             s.restLength);
}

}  // namespace

void Springs::buildIncidence(std::size_t particleCount) const {
  // A counting sort of the spring ends by particle, stable in the spring index.
  incidenceStart_.assign(particleCount + 1, 0);
  for (const Spring& s : springs_) {
    ++incidenceStart_[s.i + 1];
    ++incidenceStart_[s.j + 1];
  }
  for (std::size_t p = 0; p < particleCount; ++p)
    incidenceStart_[p + 1] += incidenceStart_[p];
  incidence_.resize(2 * springs_.size());
  std::vector<std::uint32_t> next(incidenceStart_.begin(), incidenceStart_.end() - 1);
  for (std::size_t k = 0; k < springs_.size(); ++k) {
    const auto end = static_cast<std::uint32_t>(2 * k);
    incidence_[next[springs_[k].i]++] = end;
    incidence_[next[springs_[k].j]++] = end + 1;
  }
  springForce_.resize(3 * springs_.size());
  incidenceParticles_ = particleCount;
  incidenceValid_ = true;
}

void Springs::accumulate(const ParticleState& state, double, ForceAccumulator& forces) const {
  const bool shared = threads() > 1 && chunkCount(springs_.size(), kGrain) > 1;
  if (!shared) {
    for (const Spring& s : springs_) {
      const Vec3 f = forceOf(s, state);
      forces.add(s.i, f);
      forces.add(s.j, -f);
    }
    return;
  }
  // Race-free on several threads and bit-identical to the loop above: each particle adds the
  // forces of its springs in the order of the springs, as the loop above does.
  if (!incidenceValid_ || incidenceParticles_ != state.size()) buildIncidence(state.size());
  double* force = springForce_.data();
  parallelFor(springs_.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k)
      Eigen::Map<Vec3>(force + 3 * k) = forceOf(springs_[k], state);
  });
  parallelFor(state.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      for (std::uint32_t e = incidenceStart_[p]; e < incidenceStart_[p + 1]; ++e) {
        const std::uint32_t tip = incidence_[e];
        const Eigen::Map<const Vec3> f(force + 3 * (tip >> 1));
        if (tip & 1) {
          forces.add(p, -f);
        } else {
          forces.add(p, f);
        }
      }
    }
  });
}

void Springs::addJacobian(const ParticleState& state, double, ForceJacobian& jacobian) const {
  const bool definite = jacobian.mode() == ForceJacobianMode::definite;
  Mat3 dFdl, dFdw;
  for (const Spring& s : springs_) {
    detail::springJacobian(state.position(s.i) - state.position(s.j),
                           state.velocity(s.i) - state.velocity(s.j), s.stiffness, s.damping,
                           s.restLength, definite, dFdl, dFdw);
    // F_i = F(l, w) with l = x_i - x_j, w = v_i - v_j, and F_j = -F_i.
    jacobian.addPair(s.i, s.j, dFdl, dFdw);
  }
}

void Springs::addJacobianCouplings(
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) const {
  for (const Spring& s : springs_)
    pairs.emplace_back(s.i, s.j);
}

double Springs::potentialEnergy(const ParticleState& state) const {
  double energy = 0;
  for (const Spring& s : springs_) {
    energy +=
        detail::springEnergy(state.position(s.i) - state.position(s.j), s.stiffness, s.restLength);
  }
  return energy;
}

void Springs::checkIndices(std::size_t particleCount) const {
  for (const Spring& s : springs_) {
    if (s.i >= particleCount || s.j >= particleCount) {
      throw std::invalid_argument("spring " + std::to_string(s.i) + "-" + std::to_string(s.j) +
                                  " names a particle past the last (" +
                                  std::to_string(particleCount) + " particles)");
    }
  }
}

void Springs::particlesRemoved(std::span<const std::size_t> newIndex) {
  std::erase_if(springs_, [&](const Spring& s) {
    return newIndex[s.i] == kRemoved || newIndex[s.j] == kRemoved;
  });
  for (Spring& s : springs_) {
    s.i = static_cast<std::uint32_t>(newIndex[s.i]);
    s.j = static_cast<std::uint32_t>(newIndex[s.j]);
  }
  incidenceValid_ = false;
}

}  // namespace phase
