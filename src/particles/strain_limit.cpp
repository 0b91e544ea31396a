#include "phase/particles/strain_limit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"
#include "phase/particles/force.hpp"

namespace phase {
namespace {

/// Velocity sweeps over the shortened links. Each sweep only takes energy out; a few are
/// enough, since what one leaves the next step's position sweeps catch.
constexpr int kVelocitySweeps = 4;

Eigen::Map<Vec3> position(std::span<double> state, std::uint32_t i) {
  return Eigen::Map<Vec3>(state.data() + kParticleStride * i);
}
Eigen::Map<Vec3> velocity(std::span<double> state, std::uint32_t i) {
  return Eigen::Map<Vec3>(state.data() + kParticleStride * i + 3);
}

}  // namespace

void StrainLimiter::beginGroup(std::vector<std::uint32_t> particles) {
  if (particles.empty()) throw std::invalid_argument("strain limit: a group needs particles");
  std::sort(particles.begin(), particles.end());
  if (std::adjacent_find(particles.begin(), particles.end()) != particles.end()) {
    throw std::invalid_argument("strain limit: a group names a particle twice");
  }
  groups_.push_back({links_.size(), 0, std::move(particles)});
  angularChange_.resize(groups_.size());
}

void StrainLimiter::addLink(std::uint32_t i, std::uint32_t j, double restLength,
                            double maxStretch) {
  if (groups_.empty()) throw std::invalid_argument("strain limit: a link before any group");
  if (i == j)
    throw std::invalid_argument("strain limit: both ends are particle " + std::to_string(i));
  if (!(restLength > 0) || !std::isfinite(restLength)) {
    throw std::invalid_argument("strain limit: rest length must be > 0, got " +
                                formatNumber(restLength));
  }
  if (!(maxStretch > 0) || !std::isfinite(maxStretch)) {
    throw std::invalid_argument("strain limit: max_stretch must be a number > 0, got " +
                                formatNumber(maxStretch));
  }
  Group& group = groups_.back();
  for (std::uint32_t end : {i, j}) {
    if (!std::binary_search(group.particles.begin(), group.particles.end(), end)) {
      throw std::invalid_argument("strain limit: particle " + std::to_string(end) +
                                  " is not in the link's group");
    }
  }
  links_.push_back({i, j, restLength, (1 + maxStretch) * restLength});
  ++group.linkCount;
  corrected_.resize(links_.size(), 0);
}

void StrainLimiter::setMaxSweeps(int sweeps) {
  if (sweeps < 1) throw std::invalid_argument("strain limit: at least one sweep");
  maxSweeps_ = sweeps;
}

void StrainLimiter::setOverRelaxation(double factor) {
  if (!(factor >= 1 && factor < 2)) {
    throw std::invalid_argument("strain limit: over-relaxation must be in [1, 2)");
  }
  overRelaxation_ = factor;
}

void StrainLimiter::setTolerance(double relative) {
  if (!(relative > 0) || !std::isfinite(relative)) {
    throw std::invalid_argument("strain limit: the tolerance must be > 0");
  }
  tolerance_ = relative;
}

bool StrainLimiter::withinLimit(std::span<const double> state) const {
  for (const Link& link : links_) {
    const double* xi = state.data() + kParticleStride * link.i;
    const double* xj = state.data() + kParticleStride * link.j;
    const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
    const double allowed = link.maxLength + tolerance_ * link.restLength;
    if (dx * dx + dy * dy + dz * dz > allowed * allowed) return false;
  }
  return true;
}

StrainLimitStats StrainLimiter::apply(std::span<double> state, std::span<const double> mass,
                                      std::span<const double> inverseMass,
                                      std::span<const std::uint8_t> pinned) {
  StrainLimitStats stats;
  if (links_.empty()) return stats;
  const auto weight = [&](std::uint32_t i) { return pinned[i] ? 0.0 : inverseMass[i]; };
  std::fill(angularChange_.begin(), angularChange_.end(), Vec3::Zero());

  // Positions: Gauss–Seidel sweeps in the links' order (a cloth's from its first row and
  // column on), until no link is past its limit + tolerance. Alternating the direction took
  // twice the sweeps on the flag.
  bool converged = false;
  for (int sweep = 0; sweep < maxSweeps_ && !converged; ++sweep) {
    converged = true;
    ++stats.sweeps;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const Group& group = groups_[g];
      Vec3 deltaL = Vec3::Zero();
      for (std::size_t n = 0; n < group.linkCount; ++n) {
        const std::size_t k = group.firstLink + n;
        const Link& link = links_[k];
        const double wi = weight(link.i), wj = weight(link.j), w = wi + wj;
        if (w == 0) continue;  // both ends pinned
        auto xi = position(state, link.i);
        auto xj = position(state, link.j);
        const Vec3 d = xi - xj;
        const double length = d.norm();
        const double excess = length - link.maxLength;
        if (!(excess > 0)) continue;
        if (excess > tolerance_ * link.restLength) converged = false;
        // Both ends move along the link, each by its share of the inverse mass: m_i dx_i =
        // -m_j dx_j = -s n, so the centre of mass stays; the angular momentum changes by
        // sum m dx × v = -s n × (v_i - v_j), which spinBack gives back.
        // Over-relaxed (never below the rest length): plain Gauss–Seidel needed 60 sweeps per
        // step for the flag under baraff_witkin at 1/60 s, this some 14.
        const double shortening = std::min(overRelaxation_ * excess, length - link.restLength);
        const Vec3 step = (shortening / (w * length)) * d;  // s n
        xi -= wi * step;
        xj += wj * step;
        deltaL -= step.cross(velocity(state, link.i) - velocity(state, link.j));
        ++stats.corrections;
        corrected_[k] = 1;
      }
      angularChange_[g] += deltaL;
    }
  }
  if (!converged) ++stats.unconverged;
  if (stats.corrections == 0) return stats;

  // Velocities: a shortened link's ends lose the relative speed that still stretches it, an
  // impulse along the link (m_i dv_i = -m_j dv_j), so linear momentum is kept and kinetic
  // energy only falls. Its torque (x_i - x_j) × impulse is zero up to rounding; tracked anyway.
  for (int sweep = 0; sweep < kVelocitySweeps; ++sweep) {
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const Group& group = groups_[g];
      Vec3 deltaL = Vec3::Zero();
      for (std::size_t n = 0; n < group.linkCount; ++n) {
        const std::size_t k = group.firstLink + (sweep % 2 == 0 ? n : group.linkCount - 1 - n);
        if (!corrected_[k]) continue;
        const Link& link = links_[k];
        const double wi = weight(link.i), wj = weight(link.j), w = wi + wj;
        const Vec3 d = position(state, link.i) - position(state, link.j);
        const double length2 = d.squaredNorm();
        if (length2 == 0) continue;
        auto vi = velocity(state, link.i);
        auto vj = velocity(state, link.j);
        const double rate = d.dot(vi - vj);  // |d| times the stretching speed
        if (!(rate > 0)) continue;
        const Vec3 impulse = (rate / (w * length2)) * d;  // -m_i dv_i
        vi -= wi * impulse;
        vj += wj * impulse;
        deltaL -= d.cross(impulse);
      }
      angularChange_[g] += deltaL;
    }
  }
  std::fill(corrected_.begin(), corrected_.end(), 0);

  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Group& group = groups_[g];
    if (angularChange_[g].isZero(0.0)) continue;
    const bool free = std::none_of(group.particles.begin(), group.particles.end(),
                                   [&](std::uint32_t i) { return pinned[i] != 0; });
    if (free) spinBack(group, angularChange_[g], state, mass);
  }
  return stats;
}

void StrainLimiter::spinBack(const Group& group, const Vec3& deltaL, std::span<double> state,
                             std::span<const double> mass) {
  double total = 0;
  Vec3 centre = Vec3::Zero();
  for (std::uint32_t i : group.particles) {
    total += mass[i];
    centre += mass[i] * position(state, i);
  }
  centre /= total;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : group.particles) {
    const Vec3 r = position(state, i) - centre;
    inertia += mass[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  // I omega = -deltaL; the spin omega × r adds I omega to the angular momentum about the centre
  // and nothing to the linear momentum (sum m r = 0). A group on one line has a singular I and
  // no angular momentum about that line to give back: the least-squares spin then.
  const Vec3 omega = inertia.completeOrthogonalDecomposition().solve(-deltaL);
  for (std::uint32_t i : group.particles) {
    velocity(state, i) += omega.cross(Vec3(position(state, i) - centre));
  }
}

void StrainLimiter::particlesRemoved(std::span<const std::size_t> newIndex) {
  constexpr std::size_t kRemoved = Force::kRemoved;
  std::vector<Link> kept;
  kept.reserve(links_.size());
  for (Group& group : groups_) {
    const std::size_t first = kept.size();
    for (std::size_t k = group.firstLink; k < group.firstLink + group.linkCount; ++k) {
      const Link& link = links_[k];
      if (newIndex[link.i] == kRemoved || newIndex[link.j] == kRemoved) continue;
      kept.push_back({static_cast<std::uint32_t>(newIndex[link.i]),
                      static_cast<std::uint32_t>(newIndex[link.j]), link.restLength,
                      link.maxLength});
    }
    group.firstLink = first;
    group.linkCount = kept.size() - first;
    std::erase_if(group.particles, [&](std::uint32_t i) { return newIndex[i] == kRemoved; });
    for (std::uint32_t& i : group.particles)
      i = static_cast<std::uint32_t>(newIndex[i]);
  }
  std::erase_if(groups_, [](const Group& g) { return g.particles.empty(); });
  links_ = std::move(kept);
  corrected_.assign(links_.size(), 0);
  angularChange_.resize(groups_.size());
}

}  // namespace phase
