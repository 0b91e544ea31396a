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
  chunksValid_ = false;
  scatter_.reset();
}

namespace {

// Springs (and particles) per chunk: below twice this the serial loop runs.
constexpr std::size_t kGrain = 2048;

// Inlined into both loops below (GCC kept it out of line: a call and a Vec3 through memory
// for every spring).
[[gnu::always_inline]] inline Vec3 forceOf(const Spring& s, const ParticleState& state) {
  return detail::springForce(state.position(s.i) - state.position(s.j),
                             state.velocity(s.i) - state.velocity(s.j), s.stiffness, s.damping,
                             s.restLength);
}

}  // namespace

void Springs::buildChunks(std::size_t particleCount) const {
  const std::size_t n = springs_.size();
  chunks_ = chunkCount(n, kGrain);
  // The chunk that holds all of a particle's springs, or kShared.
  constexpr std::uint32_t kNone = ~std::uint32_t{0}, kShared = kNone - 1;
  std::vector<std::uint32_t> owner(particleCount, kNone);
  for (std::size_t c = 0; c < chunks_; ++c) {
    const auto [begin, end] = chunkRange(n, chunks_, c);
    const auto chunk = static_cast<std::uint32_t>(c);
    for (std::size_t k = begin; k < end; ++k) {
      for (const std::uint32_t p : {springs_[k].i, springs_[k].j})
        owner[p] = owner[p] == kNone || owner[p] == chunk ? chunk : kShared;
    }
  }
  // The ends at boundary particles, in spring order (so chunk by chunk).
  deferredTip_.clear();
  chunkDeferred_.assign(chunks_ + 1, 0);
  for (std::size_t c = 0; c < chunks_; ++c) {
    chunkDeferred_[c] = static_cast<std::uint32_t>(deferredTip_.size());
    const auto [begin, end] = chunkRange(n, chunks_, c);
    for (std::size_t k = begin; k < end; ++k) {
      const auto tip = static_cast<std::uint32_t>(2 * k);
      if (owner[springs_[k].i] == kShared) deferredTip_.push_back(tip);
      if (owner[springs_[k].j] == kShared) deferredTip_.push_back(tip + 1);
    }
  }
  chunkDeferred_[chunks_] = static_cast<std::uint32_t>(deferredTip_.size());
  deferredForce_.assign(3 * deferredTip_.size(), 0.0);
  // Per boundary particle, its deferred ends in spring order: a counting sort, stable.
  boundary_.clear();
  for (std::size_t p = 0; p < particleCount; ++p) {
    if (owner[p] == kShared) {
      owner[p] = static_cast<std::uint32_t>(boundary_.size());  // now its boundary index
      boundary_.push_back(static_cast<std::uint32_t>(p));
    }
  }
  const auto particleOf = [&](std::uint32_t tip) {
    const Spring& s = springs_[tip >> 1];
    return tip & 1 ? s.j : s.i;
  };
  boundaryStart_.assign(boundary_.size() + 1, 0);
  for (const std::uint32_t tip : deferredTip_)
    ++boundaryStart_[owner[particleOf(tip)] + 1];
  for (std::size_t b = 0; b < boundary_.size(); ++b)
    boundaryStart_[b + 1] += boundaryStart_[b];
  boundaryEnd_.resize(deferredTip_.size());
  std::vector<std::uint32_t> next(boundaryStart_.begin(), boundaryStart_.end() - 1);
  for (std::size_t q = 0; q < deferredTip_.size(); ++q)
    boundaryEnd_[next[owner[particleOf(deferredTip_[q])]]++] = static_cast<std::uint32_t>(q);
  chunkParticles_ = particleCount;
  chunksValid_ = true;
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
  // Race-free on several threads and bit-identical to the loop above: a particle owned by a
  // chunk gets its springs' forces from that chunk alone, in spring order; a boundary particle
  // gets all of its ends from the buffer, in spring order, after the chunks. Each particle
  // therefore adds the same terms in the same order as the loop above.
  if (!chunksValid_ || chunkParticles_ != state.size()) buildChunks(state.size());
  double* buffer = deferredForce_.data();
  parallelFor(chunks_, 1, [&](std::size_t firstChunk, std::size_t lastChunk) {
    for (std::size_t c = firstChunk; c < lastChunk; ++c) {
      const auto [begin, end] = chunkRange(springs_.size(), chunks_, c);
      const std::uint32_t* tip = deferredTip_.data() + chunkDeferred_[c];
      const std::uint32_t* tipEnd = deferredTip_.data() + chunkDeferred_[c + 1];
      double* out = buffer + 3 * std::size_t{chunkDeferred_[c]};
      for (std::size_t k = begin; k < end; ++k) {
        const Spring& s = springs_[k];
        const Vec3 f = forceOf(s, state);
        const auto first = static_cast<std::uint32_t>(2 * k);
        if (tip != tipEnd && *tip == first) {
          Eigen::Map<Vec3>{out} = f;
          out += 3;
          ++tip;
        } else {
          forces.add(s.i, f);
        }
        if (tip != tipEnd && *tip == first + 1) {
          Eigen::Map<Vec3>{out} = -f;
          out += 3;
          ++tip;
        } else {
          forces.add(s.j, -f);
        }
      }
    }
  });
  parallelFor(boundary_.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; ++b) {
      for (std::uint32_t e = boundaryStart_[b]; e < boundaryStart_[b + 1]; ++e)
        forces.add(boundary_[b], Eigen::Map<const Vec3>(buffer + 3 * std::size_t{boundaryEnd_[e]}));
    }
  });
}

void Springs::addJacobian(const ParticleState& state, double, ForceJacobian& jacobian) const {
  const bool definite = jacobian.mode() == ForceJacobianMode::definite;
  if (const BlockSparseMatrix* structure = jacobian.blockStructure(); structure != nullptr) {
    if (!scatter_.matches(*structure, springs_.size())) {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
      addJacobianCouplings(pairs);
      scatter_.build(pairs, *structure);
    }
    parallelFor(springs_.size(), kGrain, [&](std::size_t begin, std::size_t end) {
      Mat3 dFdl, dFdw;
      for (std::size_t k = begin; k < end; ++k) {
        const Spring& s = springs_[scatter_.pairOfSlot(k)];
        detail::springJacobian(state.position(s.i) - state.position(s.j),
                               state.velocity(s.i) - state.velocity(s.j), s.stiffness, s.damping,
                               s.restLength, definite, dFdl, dFdw);
        double* out = scatter_.slot(k);  // row-major (Mat3 is column-major)
        for (Eigen::Index r = 0; r < 3; ++r) {
          for (Eigen::Index c = 0; c < 3; ++c) {
            out[3 * r + c] = dFdl(r, c);
            out[9 + 3 * r + c] = dFdw(r, c);
          }
        }
      }
    });
    jacobian.addPairs(scatter_);
    return;
  }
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
  chunksValid_ = false;
  scatter_.reset();
}

}  // namespace phase
