#include "phase/particles/particle_system.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>
#include "phase/ode/algebra.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/threads.hpp"
#include "phase/particles/collider.hpp"

namespace phase {

std::size_t ParticleSystem::addParticle(const Particle& p) {
  if (!(p.mass > 0) || !std::isfinite(p.mass)) {
    throw std::invalid_argument("particle mass must be positive and finite, got " +
                                formatNumber(p.mass));
  }
  if (!p.position.allFinite() || !p.velocity.allFinite()) {
    throw std::invalid_argument("particle position and velocity must be finite");
  }
  if (std::isinf(p.bornAt)) throw std::invalid_argument("particle bornAt must be finite or NaN");
  const Vec3 velocity = p.pinned ? Vec3::Zero() : p.velocity;
  state_.insert(state_.end(), {p.position.x(), p.position.y(), p.position.z(), velocity.x(),
                               velocity.y(), velocity.z()});
  mass_.push_back(p.mass);
  inverseMass_.push_back(1.0 / p.mass);
  pinned_.push_back(p.pinned ? 1 : 0);
  ghost_.push_back(0);
  contactHeld_.push_back(0);
  contactHeldLast_.push_back(0);
  contactImpulse_.push_back(0.0);
  contactNormal_.push_back(Vec3::Zero());
  expiresAt_.push_back(p.expiresAt);
  bornAt_.push_back(p.bornAt);
  return mass_.size() - 1;
}

Particle ParticleSystem::particle(std::size_t i) const {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  const ParticleState view(state_, mass_);
  return {view.position(i), view.velocity(i), mass_[i], pinned_[i] != 0, expiresAt_[i], bornAt_[i]};
}

void ParticleSystem::setPinned(std::size_t i, bool pinned) {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  pinned_[i] = pinned ? 1 : 0;
  if (pinned) std::fill_n(state_.begin() + static_cast<std::ptrdiff_t>(6 * i + 3), 3, 0.0);
}

void ParticleSystem::setGhost(std::size_t i, bool ghost) {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  ghost_[i] = ghost ? 1 : 0;
}

ParticleSystem::ContactMemory ParticleSystem::contactMemory(std::size_t i) const {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  return {contactHeldLast_[i] != 0, contactImpulse_[i]};
}

void ParticleSystem::setContactMemory(std::size_t i, const ContactMemory& memory) {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  contactHeldLast_[i] = memory.held ? 1 : 0;
  contactImpulse_[i] = memory.impulse;
}

void ParticleSystem::setPosition(std::size_t i, const Vec3& position) {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  Eigen::Map<Vec3>(state_.data() + kParticleStride * i) = position;
}

void ParticleSystem::setVelocity(std::size_t i, const Vec3& velocity) {
  if (i >= particleCount()) throw std::out_of_range("particle index out of range");
  Eigen::Map<Vec3>(state_.data() + kParticleStride * i + 3) = pinned_[i] ? Vec3::Zero() : velocity;
}

std::size_t ParticleSystem::removeExpired(double t) {
  std::vector<std::size_t> expired;
  for (std::size_t i = 0; i < particleCount(); ++i) {
    if (expiresAt_[i] <= t) expired.push_back(i);
  }
  if (!expired.empty()) removeParticles(expired);
  return expired.size();
}

void ParticleSystem::removeParticles(std::vector<std::size_t> indices) {
  const std::size_t n = particleCount();
  std::vector<std::size_t> newIndex(n, 0);
  for (std::size_t i : indices) {
    if (i >= n) throw std::out_of_range("removeParticles: index out of range");
    newIndex[i] = Force::kRemoved;
  }
  // Compact every per-particle array in place, keeping the order of the survivors.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (newIndex[i] == Force::kRemoved) continue;
    newIndex[i] = kept;
    std::copy_n(state_.begin() + static_cast<std::ptrdiff_t>(kParticleStride * i), kParticleStride,
                state_.begin() + static_cast<std::ptrdiff_t>(kParticleStride * kept));
    mass_[kept] = mass_[i];
    inverseMass_[kept] = inverseMass_[i];
    pinned_[kept] = pinned_[i];
    ghost_[kept] = ghost_[i];
    contactHeld_[kept] = contactHeld_[i];
    contactHeldLast_[kept] = contactHeldLast_[i];
    contactImpulse_[kept] = contactImpulse_[i];
    contactNormal_[kept] = contactNormal_[i];
    expiresAt_[kept] = expiresAt_[i];
    bornAt_[kept] = bornAt_[i];
    ++kept;
  }
  state_.resize(kParticleStride * kept);
  mass_.resize(kept);
  inverseMass_.resize(kept);
  pinned_.resize(kept);
  ghost_.resize(kept);
  contactHeld_.resize(kept);
  contactHeldLast_.resize(kept);
  contactImpulse_.resize(kept);
  contactNormal_.resize(kept);
  expiresAt_.resize(kept);
  bornAt_.resize(kept);
  // survivorsBefore[k]: how many of the first k triangles remain, so that each surface's range
  // moves with its triangles (the order of the survivors is kept).
  const auto gone = [&](const Triangle& tri) {
    return newIndex[tri[0]] == Force::kRemoved || newIndex[tri[1]] == Force::kRemoved ||
           newIndex[tri[2]] == Force::kRemoved;
  };
  std::vector<std::size_t> survivorsBefore(triangles_.size() + 1, 0);
  for (std::size_t k = 0; k < triangles_.size(); ++k)
    survivorsBefore[k + 1] = survivorsBefore[k] + (gone(triangles_[k]) ? 0 : 1);
  std::erase_if(triangles_, gone);
  for (Surface& s : surfaces_) {
    const std::size_t end = s.firstTriangle + s.triangleCount;
    s.firstTriangle = survivorsBefore[s.firstTriangle];
    s.triangleCount = survivorsBefore[end] - s.firstTriangle;
    std::size_t k = 0;
    for (std::size_t j = 0; j < s.particles.size(); ++j) {
      if (newIndex[s.particles[j]] == Force::kRemoved) continue;
      s.particles[k] = static_cast<std::uint32_t>(newIndex[s.particles[j]]);
      s.uv[k++] = s.uv[j];
    }
    s.particles.resize(k);
    s.uv.resize(k);
  }
  for (Triangle& tri : triangles_) {
    for (auto& v : tri)
      v = static_cast<std::uint32_t>(newIndex[v]);
  }
  for (auto& force : forces_)
    force->particlesRemoved(newIndex);
  strainLimiter_.particlesRemoved(newIndex);
  if (!selfCollision_.empty()) selfCollision_.particlesRemoved(newIndex);
}

void ParticleSystem::addTriangle(const Triangle& triangle) {
  for (auto v : triangle) {
    if (v >= particleCount()) {
      throw std::invalid_argument("triangle names particle " + std::to_string(v) +
                                  ", past the last (" + std::to_string(particleCount()) +
                                  " particles)");
    }
  }
  if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[0] == triangle[2]) {
    throw std::invalid_argument("triangle has a repeated corner");
  }
  triangles_.push_back(triangle);
}

void ParticleSystem::checkSurfaceName(const std::string& name) const {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  // The name becomes an OBJ object's name, where a space or a newline would break the line.
  if (!ok) {
    throw std::invalid_argument("surface name '" + name +
                                "': a name is letters, digits, '_', '-' and '.', and not empty");
  }
  for (const Surface& s : surfaces_) {
    if (s.name == name) {
      throw std::invalid_argument("surface name '" + name + "' is taken by another surface");
    }
  }
}

std::size_t ParticleSystem::addSurface(Surface surface) {
  checkSurfaceName(surface.name);
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("surface '" + surface.name + "': " + what);
  };
  if (surface.firstTriangle > triangles_.size() ||
      surface.triangleCount > triangles_.size() - surface.firstTriangle) {
    fail("triangles " + std::to_string(surface.firstTriangle) + ".." +
         std::to_string(surface.firstTriangle + surface.triangleCount) + " are past the last (" +
         std::to_string(triangles_.size()) + " triangles)");
  }
  if (surface.uv.size() != surface.particles.size()) {
    fail("has " + std::to_string(surface.particles.size()) + " particles but " +
         std::to_string(surface.uv.size()) + " uv pairs");
  }
  std::vector<bool> seen(particleCount(), false);
  for (std::size_t k = 0; k < surface.particles.size(); ++k) {
    const std::uint32_t i = surface.particles[k];
    if (i >= particleCount()) fail("names particle " + std::to_string(i) + ", past the last");
    if (seen[i]) fail("names particle " + std::to_string(i) + " twice");
    seen[i] = true;
    for (double c : surface.uv[k]) {
      if (!(c >= 0 && c <= 1)) fail("uv " + formatNumber(c) + " is outside [0, 1]");
    }
  }
  surfaces_.push_back(std::move(surface));
  return surfaces_.size() - 1;
}

void ParticleSystem::addForceImpl(std::unique_ptr<Force> force) {
  if (!force) throw std::invalid_argument("addForce: null force");
  force->checkIndices(particleCount());
  forces_.push_back(std::move(force));
}

void ParticleSystem::getState(std::span<double> X) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::getState");
  copyVector(state_, X);
}

void ParticleSystem::setState(std::span<const double> X) {
  requireSize(X.size(), state_.size(), "ParticleSystem::setState");
  copyVector(X, state_);
}

void ParticleSystem::evaluateDerivatives(std::span<const double> X, double t,
                                         std::span<double> dXdt) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::evaluateDerivatives (X)");
  requireSize(dXdt.size(), state_.size(), "ParticleSystem::evaluateDerivatives (dXdt)");
  const std::size_t n = particleCount();
  const ParticleState state(X, mass_);
  ForceAccumulator accumulator(dXdt);
  // Each particle's force is 0 + F_1 + F_2 + ... in the order of forces_, then dv/dt = F / m.
  // A per-particle force (Force::perParticle) adds to its own particle alone, so the runs of
  // such forces at the start and at the end of forces_ are fused with the passes that clear
  // the accumulators and that divide by the mass: each chunk of particles is read once while
  // it is in cache, and every particle still adds the same terms in the same order, so the
  // result is bit-identical to one pass per force, on any number of threads.
  const std::size_t count = forces_.size();
  std::size_t lead = 0;  // forces_[0, lead) are per particle
  while (lead < count && forces_[lead]->perParticle())
    ++lead;
  std::size_t tail = count;  // and so are forces_[tail, count)
  while (tail > lead && forces_[tail - 1]->perParticle())
    --tail;
  const auto grainOf = [&](std::size_t first, std::size_t last) {
    std::size_t grain = kParticleGrain;
    for (std::size_t k = first; k < last; ++k)
      grain = std::min(grain, forces_[k]->rangeGrain());
    return grain;
  };
  const auto addRange = [&](std::size_t first, std::size_t last, std::size_t begin,
                            std::size_t end) {
    for (std::size_t k = first; k < last; ++k)
      forces_[k]->accumulateRange(state, t, accumulator, begin, end);
  };
  // dx/dt = v, and F = 0 plus the leading per-particle forces.
  const auto start = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const double* x = X.data() + kParticleStride * i;
      double* d = dXdt.data() + kParticleStride * i;
      d[0] = x[3];
      d[1] = x[4];
      d[2] = x[5];
      d[3] = d[4] = d[5] = 0;
    }
    addRange(0, lead, begin, end);
  };
  // The trailing per-particle forces, then dv/dt = F / m; a pinned particle neither moves nor
  // accelerates.
  const auto finish = [&](std::size_t begin, std::size_t end) {
    addRange(tail, count, begin, end);
    for (std::size_t i = begin; i < end; ++i) {
      double* d = dXdt.data() + kParticleStride * i;
      const double scale = pinned_[i] ? 0.0 : inverseMass_[i];
      if (pinned_[i]) d[0] = d[1] = d[2] = 0;
      d[3] *= scale;
      d[4] *= scale;
      d[5] *= scale;
    }
  };
  if (lead == count) {  // every force is per particle: one pass
    parallelFor(n, grainOf(0, count), [&](std::size_t begin, std::size_t end) {
      start(begin, end);
      finish(begin, end);
    });
    return;
  }
  parallelFor(n, grainOf(0, lead), start);
  // The forces in between, each sharing its own loops (threads.hpp); a run of per-particle
  // forces among them shares one pass.
  for (std::size_t k = lead; k < tail;) {
    if (!forces_[k]->perParticle()) {
      forces_[k]->accumulate(state, t, accumulator);
      ++k;
      continue;
    }
    std::size_t last = k + 1;
    while (last < tail && forces_[last]->perParticle())
      ++last;
    parallelFor(n, grainOf(k, last),
                [&](std::size_t begin, std::size_t end) { addRange(k, last, begin, end); });
    k = last;
  }
  parallelFor(n, grainOf(tail, count), finish);
}

Energy ParticleSystem::energy(std::span<const double> X) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::energy");
  const ParticleState state(X, mass_);
  Energy e;
  for (std::size_t i = 0; i < particleCount(); ++i) {
    e.kinetic += 0.5 * mass_[i] * state.velocity(i).squaredNorm();
  }
  for (const auto& force : forces_)
    e.potential += force->potentialEnergy(state);
  return e;
}

void ParticleSystem::massDiagonal(std::span<double> m) const {
  requireSize(m.size(), 3 * particleCount(), "ParticleSystem::massDiagonal");
  for (std::size_t i = 0; i < particleCount(); ++i)
    m[3 * i] = m[3 * i + 1] = m[3 * i + 2] = mass_[i];
}

void ParticleSystem::constraintFilter(std::span<double> s) const {
  requireSize(s.size(), 3 * particleCount(), "ParticleSystem::constraintFilter");
  for (std::size_t i = 0; i < particleCount(); ++i)
    s[3 * i] = s[3 * i + 1] = s[3 * i + 2] = pinned_[i] ? 0.0 : 1.0;
}

std::vector<std::string_view> ParticleSystem::explicitForces() const {
  std::vector<std::string_view> names;
  for (const auto& force : forces_) {
    if (!force->hasJacobian()) names.push_back(force->name());
  }
  return names;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> ParticleSystem::couplings() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < particleCount(); ++i)
    pairs.emplace_back(i, i);
  for (const auto& force : forces_)
    force->addJacobianCouplings(pairs);
  return pairs;
}

Eigen::SparseMatrix<double> ParticleSystem::jacobianPattern() const {
  // X = [x_1, v_1, ...]: x_i' = v_i, v_i' = F_i(x_j, v_j, t) / m_i over the coupled j.
  std::vector<Eigen::Triplet<double>> triplets;
  const auto pairs = couplings();
  triplets.reserve(pairs.size() * 72 + 3 * particleCount());
  const auto add = [&](std::size_t row, std::size_t col) {
    triplets.emplace_back(static_cast<int>(row), static_cast<int>(col), 0.0);
  };
  for (std::size_t i = 0; i < particleCount(); ++i) {
    for (std::size_t c = 0; c < 3; ++c)
      add(kParticleStride * i + c, kParticleStride * i + 3 + c);
  }
  for (const auto& [i, j] : pairs) {
    for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
      for (std::size_t r = 3; r < 6; ++r) {
        for (std::size_t c = 0; c < 6; ++c)
          add(kParticleStride * a + r, kParticleStride * b + c);
      }
    }
  }
  const auto n = static_cast<Eigen::Index>(dimension());
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.setFromTriplets(triplets.begin(), triplets.end());  // duplicates merge
  pattern.makeCompressed();
  return pattern;
}

Eigen::SparseMatrix<double> ParticleSystem::forceJacobianPattern() const {
  const auto pairs = couplings();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(pairs.size() * 18);
  for (const auto& [i, j] : pairs) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        triplets.emplace_back(static_cast<int>(3 * i) + r, static_cast<int>(3 * j) + c, 0.0);
        triplets.emplace_back(static_cast<int>(3 * j) + r, static_cast<int>(3 * i) + c, 0.0);
      }
    }
  }
  const auto n = static_cast<Eigen::Index>(3 * particleCount());
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.setFromTriplets(triplets.begin(), triplets.end());  // duplicates merge
  pattern.makeCompressed();
  return pattern;
}

void ParticleSystem::forceJacobians(std::span<const double> X, double t,
                                    Eigen::SparseMatrix<double>& dFdx,
                                    Eigen::SparseMatrix<double>& dFdv,
                                    ForceJacobianMode mode) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::forceJacobians (X)");
  std::fill_n(dFdx.valuePtr(), dFdx.nonZeros(), 0.0);
  std::fill_n(dFdv.valuePtr(), dFdv.nonZeros(), 0.0);
  ForceJacobian jacobian(dFdx, dFdv, mode);
  addForceJacobians(X, t, jacobian);
}

void ParticleSystem::forceJacobianBlocks(std::span<const double> X, double t,
                                         BlockSparseMatrix& dFdx, BlockSparseMatrix& dFdv,
                                         ForceJacobianMode mode) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::forceJacobianBlocks (X)");
  dFdx.setZero();
  dFdv.setZero();
  ForceJacobian jacobian(dFdx, dFdv, mode);
  addForceJacobians(X, t, jacobian);
}

void ParticleSystem::addForceJacobians(std::span<const double> X, double t,
                                       ForceJacobian& jacobian) const {
  const ParticleState state(X, mass_);
  for (const auto& force : forces_) {
    if (force->hasJacobian()) force->addJacobian(state, t, jacobian);  // else explicit: zero
  }
}

bool ParticleSystem::hasBlockConstraints() const {
  return contactColliders_ != nullptr && !contactColliders_->empty();
}

void ParticleSystem::blockConstraints(std::span<const double> X, std::span<const double> dXdt,
                                      double t, double h, const BlockConstraints& out) const {
  requireSize(X.size(), state_.size(), "ParticleSystem::blockConstraints (X)");
  requireSize(dXdt.size(), state_.size(), "ParticleSystem::blockConstraints (dXdt)");
  if (contactColliders_ == nullptr) return;
  const std::size_t n = particleCount();
  const bool trialPass = !out.trial.empty();
  if (!trialPass) std::fill(contactHeld_.begin(), contactHeld_.end(), 0);
  const auto& colliders = contactColliders_->all();
  std::uint64_t held = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (pinned_[i] || ghost_[i] || (trialPass && contactHeld_[i])) continue;
    const Eigen::Map<const Vec3> x(X.data() + kParticleStride * i);
    const Eigen::Map<const Vec3> v(X.data() + kParticleStride * i + 3);
    const Eigen::Map<const Vec3> a(dXdt.data() + kParticleStride * i + 3);
    // A contact that pulled the particle in over the last step is released (section 5.3)
    // unless the particle is inside, or the trial end state of this step is.
    const bool released = contactHeldLast_[i] && contactImpulse_[i] < 0;
    // The collider the particle is held against: of those it touches, the one it approaches
    // fastest.
    const Collider* contact = nullptr;
    double closest = 0, depth = 0;
    Vec3 normal = Vec3::Zero(), colliderVelocity = Vec3::Zero();
    for (const auto& collider : colliders) {
      Vec3 nc;
      const double d = collider->distance(x, t, nc);
      const Vec3 vc = collider->velocity(x - d * nc, t + h);
      const double reach = d + h * (v - vc).dot(nc);
      bool touches = false;
      if (trialPass) {  // the trial end state is inside
        Vec3 unused;
        const Eigen::Map<const Vec3> x1(out.trial.data() + kParticleStride * i);
        touches = collider->distance(x1, t + h, unused) < 0;
      } else {
        // A released particle leaves the surface with the normal velocity of the surface, so
        // only the trial (or being inside) holds it again.
        touches = d < 0 || (!released && (reach <= 0 || d <= kContactDistance));
      }
      if (!touches) continue;
      if (contact == nullptr || reach < closest) {
        contact = collider.get();
        closest = reach;
        depth = d;
        normal = nc;
        colliderVelocity = vc;
      }
    }
    if (contact == nullptr) continue;
    ++held;
    contactHeld_[i] = 1;
    contactNormal_[i] = normal;
    const Vec3& nn = normal;
    const double target = -std::max(depth, 0.0) / h;  // relative normal velocity at t + h
    // The relative velocity at t + h without the contact: the trial's, else by the explicit
    // forces alone.
    const Vec3 predicted =
        (trialPass ? Vec3(Eigen::Map<const Vec3>(out.trial.data() + kParticleStride * i + 3))
                   : Vec3(v + h * a)) -
        colliderVelocity;
    // The normal velocity change the contact supplies: the last step's impulse where it held
    // the particle and pushed, else the prediction's.
    const double normalChange = contactHeldLast_[i] && contactImpulse_[i] > 0
                                    ? contactImpulse_[i] * inverseMass_[i]
                                    : std::max(target - predicted.dot(nn), 0.0);
    const Vec3 tangential = predicted - predicted.dot(nn) * nn;
    const double mu = contact->material().friction;
    double* S = out.filter.data() + 9 * i;
    double* z = out.velocityChange.data() + 3 * i;
    double* y = out.positionChange.data() + 3 * i;
    double* force = out.force.data() + 3 * i;
    const Vec3 correction = -std::min(depth, 0.0) * nn;
    for (int r = 0; r < 3; ++r)
      y[r] = correction[r];
    if (mu > 0 && tangential.norm() <= mu * normalChange) {
      // Static friction: the whole velocity is prescribed (the collider's, plus the normal
      // target), S = 0.
      const Vec3 change = colliderVelocity + target * nn - v;
      for (int r = 0; r < 3; ++r) {
        z[r] = change[r];
        force[r] = 0;
        for (int c = 0; c < 3; ++c)
          S[3 * r + c] = 0;
      }
      continue;
    }
    const Vec3 change = ((colliderVelocity - v).dot(nn) + target) * nn;
    for (int r = 0; r < 3; ++r) {
      z[r] = change[r];
      for (int c = 0; c < 3; ++c)
        S[3 * r + c] = (r == c ? 1.0 : 0.0) - nn[r] * nn[c];
    }
    // Sliding friction against the current tangential relative velocity (the prediction's
    // direction from rest). A particle moving along the normal has a tangential part at the
    // level of rounding, whose direction is noise: from rest too, then. The direction is
    // projected once more, so that the force has no normal part beyond rounding (a noisy
    // direction had one of 1e-3 of the force, against the normal the contact prescribes).
    const Vec3 relative = v - colliderVelocity;
    const Vec3 sliding = relative - relative.dot(nn) * nn;
    const bool moving = sliding.norm() > 1e-9 * relative.norm();
    Vec3 direction = moving ? sliding : tangential;
    direction -= direction.dot(nn) * nn;
    const double speed = direction.norm();
    const Vec3 friction = mu > 0 && speed > 0
                              ? Vec3((-mu * mass_[i] * normalChange / h / speed) * direction)
                              : Vec3(Vec3::Zero());
    for (int r = 0; r < 3; ++r)
      force[r] = friction[r];
  }
  contactStats_.solveContacts += held;
}

void ParticleSystem::constraintImpulses(std::span<const double> X,
                                        std::span<const double> impulse) {
  requireSize(X.size(), state_.size(), "ParticleSystem::constraintImpulses (X)");
  requireSize(impulse.size(), 3 * particleCount(), "ParticleSystem::constraintImpulses");
  for (std::size_t i = 0; i < particleCount(); ++i) {
    contactHeldLast_[i] = contactHeld_[i];
    contactImpulse_[i] = contactHeld_[i]
                             ? Eigen::Map<const Vec3>(impulse.data() + 3 * i).dot(contactNormal_[i])
                             : 0.0;
  }
}

}  // namespace phase
